"""Wall time of the whole mat sequence (fill, settle, press, hold, bond, unload, eject, bend) per
fidelity profile, one YADE run each on one core.

    .venv/bin/python benchmarks/bending_walltime.py [--profiles tiny quick] [--seed 1] [--out DIR]

Prints one line per profile: particles, steps, simulated time, YADE wall time (from its own
result.json), the CPU time the YADE process used (what one idle core would take: on a shared,
loaded machine wall time overstates it), the whole command's wall time, and the bending strength.
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from demcal.config import load_config
from demcal.sim.bending_cli import run_bending
from demcal.sim.yade_runner import SimulationError


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profiles", nargs="+", default=["tiny"])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--config", default=None)
    ap.add_argument("--out", default=None, help="keep the runs here (default: a temporary folder)")
    args = ap.parse_args(argv)
    cfg = load_config(args.config)
    root = Path(args.out or tempfile.mkdtemp(prefix="bending_bench_"))
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"{'profile':10s} {'particles':>9s} {'steps':>8s} {'sim s':>7s} {'yade s':>8s} {'cpu s':>7s} "
          f"{'total s':>8s} {'strength Pa':>12s}")
    for prof in args.profiles:
        t0 = time.time()
        cpu0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            res = run_bending(cfg, prof, args.seed, {}, root / prof)
        except SimulationError as exc:
            print(f"{prof:10s} FAILED: {str(exc).splitlines()[0]}")
            continue
        cpu1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (cpu1.ru_utime - cpu0.ru_utime) + (cpu1.ru_stime - cpu0.ru_stime)
        sim = res["simulation"]
        sim_t = sim["simulated_time_compaction_s"] + sim["simulated_time_bonded_s"]
        print(f"{prof:10s} {sim['n_particles']:9d} {sim['steps_total']:8d} {sim_t:7.3f} "
              f"{sim['wall_time_s']:8.1f} {cpu:7.1f} {time.time() - t0:8.1f} {res['bending_strength_Pa']:12.0f}",
              flush=True)
    print(f"runs in {root}; load average now {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
