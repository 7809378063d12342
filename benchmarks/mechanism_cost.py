"""Python cost of the mechanisms that act through PyRunners, per contact and step: 300 isolated
touching RRS pairs (600 spheres, E/100), 600 steps with and without the mechanism, in one YADE
process each (yade_scripts/mechanism_probe.py, kind `cost`).

    .venv/bin/python benchmarks/mechanism_cost.py [--pairs 300] [--steps 600]

Prints, per mechanism: seconds per step of the base scene and with the mechanism, their ratio in
the same process, and the extra microseconds per contact-step (docs/mechanisms.md quotes these).
A loaded machine inflates every figure; the load average is printed first.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "physics"))  # the probes' parameter builder, shared with the tests

from demcal.sim import yade_runner  # noqa: E402
from demcal.sim.scaling import mechanism_entry  # noqa: E402
from yade_helpers import probe_params  # noqa: E402

MECHANISMS = ("capillary_bridges", "consolidation_adhesion", "hold_relaxation")


def cost_params(name: str, pairs: int, steps: int) -> dict:
    p = probe_params("cost", "RRS-RRS", n_pairs=pairs, steps=steps, tested=[name])
    for m in p["materials"].values():
        m["young_modulus"] /= 100.0
    p["contact_model"]["mechanisms"] += [mechanism_entry({"name": name}, 1.0, 1.0)]
    p["probe"]["material"] = "RRS"
    return p


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=300)
    ap.add_argument("--steps", type=int, default=600)
    args = ap.parse_args(argv)
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs")
    print(f"{'mechanism':24s} {'base ms/step':>12s} {'with ms/step':>12s} {'ratio':>6s} {'us/contact-step':>16s}")
    for name in MECHANISMS:
        with tempfile.TemporaryDirectory() as out:
            res = yade_runner.run_script("mechanism_probe.py", cost_params(name, args.pairs, args.steps),
                                         Path(out), timeout=600)
        base, with_ = res["s_per_step_base"], res["s_per_step_with"]
        print(f"{name:24s} {1e3 * base:12.3f} {1e3 * with_:12.3f} {with_ / base:6.2f} {res['us_per_contact_step']:16.2f}")


if __name__ == "__main__":
    main()
