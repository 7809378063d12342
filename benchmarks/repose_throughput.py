"""Benchmark of the repose run: throughput of our engines against a bare YADE loop and leaner
laws on the same settled packing (ratios from one run), and the wall time of whole runs per profile.

    .venv/bin/python benchmarks/repose_throughput.py [--profile tiny] [--steps 2000] [--walltime tiny,quick]

Prints a table; nothing is asserted (speed targets are read, not unit-tested). Run it on an
otherwise idle machine: other jobs on the same cores change every figure.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "workflow"))

from demcal.config import load_config  # noqa: E402
from demcal.sim.params import repose_params  # noqa: E402
from demcal.sim.repose_cli import run_repose  # noqa: E402
from demcal.sim.yade_runner import run_script  # noqa: E402


def throughput(cfg, profile, steps, seed):
    params = repose_params(cfg, profile, seed, {})
    params["numerics"]["benchmark_steps"] = steps
    with tempfile.TemporaryDirectory() as d:
        run_script("repose.py", params, Path(d))
        return json.loads((Path(d) / "throughput.json").read_text())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=None)
    ap.add_argument("--profile", default="tiny")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--walltime", default="tiny", help="comma-separated profiles to time end to end ('' for none)")
    args = ap.parse_args()
    cfg = load_config(args.config)

    t = throughput(cfg, args.profile, args.steps, args.seed)
    print(f"\nThroughput on the settled sample, profile {args.profile}: {t['n_spheres']} spheres, "
          f"{t['steps']} steps per variant, one core (OMP_NUM_THREADS=1)")
    bare = t["variants"]["bare loop, same Mindlin law (adhesion + rolling moment)"]["sphere_steps_per_s"]
    print(f"{'variant':62s} {'sphere-steps/s':>15s} {'vs bare':>8s}")
    for name, v in t["variants"].items():
        print(f"{name:62s} {v['sphere_steps_per_s']:15.3e} {v['sphere_steps_per_s'] / bare:8.2f}")
    ours = t["variants"]["demcal repose engines (law + pair updater + watchdog)"]["sphere_steps_per_s"]
    print(f"overhead of demcal over the bare loop: {bare / ours:.3f}x (target <= 1.10x)")
    print("LIGGGHTS 3.8 comparison: not run by this benchmark yet (see README, 'Performance').")

    profiles = [p for p in args.walltime.split(",") if p]
    if profiles:
        print(f"\nWall time of one whole repose run (fill, settle, lift, rest, measurement):")
        for prof in profiles:
            with tempfile.TemporaryDirectory() as d:
                t0 = time.time()
                r = run_repose(cfg, prof, args.seed, {}, Path(d))
                print(f"  {prof:9s} {time.time() - t0:7.1f} s wall, {r['n_particles']} particles, "
                      f"{r['simulated_time_s']:.2f} s simulated, angle {r['angle_deg']:.2f} deg")


if __name__ == "__main__":
    main()
