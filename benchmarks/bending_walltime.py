"""Wall time of the whole mat sequence (fill, settle, press, hold, bond, unload, eject, bend) per
fidelity profile, one YADE run each on one core.

    .venv/bin/python benchmarks/bending_walltime.py [--profiles tiny quick] [--seed 1] [--out DIR]

Prints one line per profile: particles, steps, simulated time, YADE wall time (from its own
result.json) and the whole command's wall time, plus the bending strength for orientation.
"""
from __future__ import annotations

import argparse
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
    print(f"{'profile':10s} {'particles':>9s} {'steps':>8s} {'sim s':>7s} {'yade s':>8s} {'total s':>8s} "
          f"{'strength Pa':>12s}")
    for prof in args.profiles:
        t0 = time.time()
        try:
            res = run_bending(cfg, prof, args.seed, {}, root / prof)
        except SimulationError as exc:
            print(f"{prof:10s} FAILED: {str(exc).splitlines()[0]}")
            continue
        sim = res["simulation"]
        sim_t = sim["simulated_time_compaction_s"] + sim["simulated_time_bonded_s"]
        print(f"{prof:10s} {sim['n_particles']:9d} {sim['steps_total']:8d} {sim_t:7.3f} "
              f"{sim['wall_time_s']:8.1f} {time.time() - t0:8.1f} {res['bending_strength_Pa']:12.0f}",
              flush=True)
    print(f"runs in {root}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
