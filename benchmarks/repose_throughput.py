"""Benchmark of the repose run: throughput of our engines against a bare YADE loop, leaner laws
and LIGGGHTS 3.8 on the same settled packing (ratios from one run), and the wall time of whole
runs per profile.

    .venv/bin/python benchmarks/repose_throughput.py [--profile tiny] [--steps 2000] [--walltime tiny,quick]
                                                     [--no-liggghts]

LIGGGHTS runs the packing YADE timed (timed_state.json), see benchmarks/liggghts_bench.py.

Prints a table; nothing is asserted (speed targets are read, not unit-tested). Run it on an
otherwise idle machine: other jobs on the same cores change every figure.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parent))

from demcal.config import load_config  # noqa: E402
from demcal.sim.repose_params import repose_params  # noqa: E402
from demcal.sim.repose_cli import run_repose  # noqa: E402
from demcal.sim.yade_runner import run_script  # noqa: E402
from liggghts_bench import LIGGGHTS, run_liggghts, describe  # noqa: E402

OURS = "demcal repose engines (law + pair updater + watchdog)"
BARE = "bare loop, same Mindlin law (adhesion + rolling moment)"


def throughput(cfg, profile, steps, seed, liggghts):
    """YADE variants, then (unless liggghts is None) LIGGGHTS on the state YADE timed."""
    params = repose_params(cfg, profile, seed, {})
    params["numerics"]["benchmark_steps"] = steps
    with tempfile.TemporaryDirectory() as d:
        run_script("repose.py", params, Path(d))
        t = json.loads((Path(d) / "throughput.json").read_text())
        t["liggghts"] = run_liggghts(Path(d) / "timed_state.json", liggghts) if liggghts else None
        return t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=None)
    ap.add_argument("--profile", default="tiny")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--walltime", default="tiny", help="comma-separated profiles to time end to end ('' for none)")
    ap.add_argument("--liggghts", default=LIGGGHTS, help="LIGGGHTS 3.8 binary (Debian: /usr/bin/liggghts)")
    ap.add_argument("--no-liggghts", action="store_true", help="skip the LIGGGHTS comparison")
    args = ap.parse_args()
    cfg = load_config(args.config)
    binary = None if args.no_liggghts else shutil.which(args.liggghts) or (
        args.liggghts if os.access(args.liggghts, os.X_OK) else None)
    if not args.no_liggghts and binary is None:
        sys.exit(f"LIGGGHTS not found at {args.liggghts}: install Debian's `liggghts` or pass --no-liggghts")

    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} "
          f"(1/5/15 min, {os.cpu_count()} cores)")
    t = throughput(cfg, args.profile, args.steps, args.seed, binary)
    print(f"\nThroughput on the settled sample, profile {args.profile}: {t['n_spheres']} spheres, "
          f"{t['steps']} steps per variant, best of {t['rounds']} interleaved rounds, one core (OMP_NUM_THREADS=1)")
    bare = t["variants"][BARE]["sphere_steps_per_s"]
    ours = t["variants"][OURS]["sphere_steps_per_s"]
    print(f"{'variant':62s} {'sphere-steps/s':>15s} {'vs bare':>8s}")
    order = [OURS, BARE] + sorted(n for n in t["variants"] if n not in (OURS, BARE))
    for name in order:
        v = t["variants"][name]
        print(f"{name:62s} {v['sphere_steps_per_s']:15.3e} {v['sphere_steps_per_s'] / bare:8.2f}")
    lg = t["liggghts"]
    if lg:
        name = "LIGGGHTS 3.8: hertz, history, sjkr, cdt (clump members free)"
        print(f"{name:62s} {lg['sphere_steps_per_s']:15.3e} {lg['sphere_steps_per_s'] / bare:8.2f}")
    print(f"\nours/bare (overhead, time per step): {bare / ours:.3f}x (target <= 1.10x)")
    shares = sorted(t["engine_shares_ours"].items(), key=lambda kv: -kv[1])
    print("our step time per engine (O.timingEnabled): "
          + ", ".join(f"{name} {100 * f:.1f} %" for name, f in shares))
    if lg:
        print(f"LIGGGHTS/ours (throughput): {lg['sphere_steps_per_s'] / ours:.2f}x")
        print(f"LIGGGHTS/bare (throughput): {lg['sphere_steps_per_s'] / bare:.2f}x")
        print(describe(lg))
        names = sorted(lg["types"], key=lg["types"].get)
        k = len(names)
        print(f"LIGGGHTS types {', '.join(f'{i}={m}' for m, i in sorted(lg['types'].items(), key=lambda kv: kv[1]))}; "
              f"dt {lg['dt_s']:.4g} s, neighbor skin {lg['skin_m'] * 1e3:.2f} mm (2 x YADE verletDist), "
              f"check every step")
        for key in ("cohesion", "rolling"):
            vals = lg["pair_tables"][key]
            print(f"  {key:9s} " + "  ".join(f"{names[i // k]}-{names[i % k]} {v:.4g}"
                                             for i, v in enumerate(vals) if i // k <= i % k))
    else:
        print("LIGGGHTS 3.8 comparison: skipped (--no-liggghts)")
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")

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
