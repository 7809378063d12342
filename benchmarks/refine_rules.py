"""The two refinement rules side by side on a synthetic truth with the measured noise (no YADE):
`one_setting` (the interval of the last round's own seeds) and `pooled_line` (the interval of a
line through every refine run). Prints, per noise level: draws calibrated with the true angle within
tolerance, calibrated with it outside (a false verification), and the DEM runs spent.

    .venv/bin/python benchmarks/refine_rules.py [--draws 200] [--seed-base 5000] [--budget 250]

The truth, the model hand-over and the simulator are those of tests/calibrate/test_refine_rule.py
(a smooth function of 3 coded factors; an optimum ~10 deg short, a direction up to ~35 deg off, a
slope off by 0.5-2x). Two noise kinds: `shared` (a packing effect of sd 0.89 x total shared by
every setting of one seed, plus a run's own scatter: common random numbers help the one-setting
rule) and `independent` (every run its own draw: a pile's pour decorrelates the packing,
docs/mechanisms.md). Target 37.36 deg, tolerance 2 deg.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "workflow"), str(ROOT / "tests" / "calibrate")]

from demcal.calibrate.refine import CALIBRATED, run_refinement  # noqa: E402
from demcal.calibrate.refine_pooled import RULES  # noqa: E402
from test_refine_rule import TARGET, Simulator, biased_model_rule, truth  # noqa: E402


def accurate_model_rule(rng, tolerance=2.0, max_runs=250):
    """A hand-over like the default study's in YADE (2026-12-15/21: its optimum's first 8-43 runs
    within ~1 deg of the target): a setting whose true angle is target +- 1.5 deg, the gradient's
    direction within ~10 deg, its slope off by a factor 0.7-1.4."""
    from demcal.calibrate.refine import RefinementRule
    from test_refine_rule import gradient
    x = np.array([-0.3, 0.0, 0.2]) + rng.uniform(-0.15, 0.15, 3)
    want = TARGET + rng.uniform(-1.5, 1.5)
    for _ in range(50):  # Newton along the gradient to the setting whose true angle is `want`
        g = gradient(x)
        x = x + (want - truth(x)) * g / float(g @ g)
    g = gradient(x)
    direction = g + rng.normal(0.0, 0.1 * np.linalg.norm(g) / np.sqrt(3), 3)
    unit = direction / np.linalg.norm(direction)
    slope = float(g @ unit) * rng.uniform(0.7, 1.4)
    return RefinementRule(start=x, direction=direction, model_slope=slope, target=TARGET, tolerance=tolerance,
                          max_runs=max_runs)


def reversed_model_rule(rng, tolerance=2.0, max_runs=250):
    """The biased hand-over with its direction reversed and its slope kept: the model says the angle
    rises along the line where it falls (the lift-30 search's hand-over in YADE, 2026-12-25)."""
    from demcal.calibrate.refine import RefinementRule
    b = biased_model_rule(rng, tolerance=tolerance, max_runs=max_runs)
    return RefinementRule(start=b.start, direction=-b.direction, model_slope=b.model_slope, target=b.target,
                          tolerance=tolerance, max_runs=max_runs)


HANDOVERS = {"biased": biased_model_rule, "accurate": accurate_model_rule, "reversed": reversed_model_rule}


def without_contrary_slope():
    """The rules as they were before 2026-12-25: a slope measured against the model's sign never steers."""
    from demcal.calibrate.refine import RefinementRule
    from demcal.calibrate.refine_pooled import PooledLineRule
    RefinementRule.contrary_slope = lambda self, rounds: None
    PooledLineRule.steering_slope = lambda self, line: (float(line.beta[1]) if line.beta[1] * self.model_slope > 0
                                                        else self.model_slope)


def study(rule_name: str, noise: str, sd: float, draws: int, seed_base: int, budget: int, tol: float = 2.0,
          handover: str = "biased", pass_quantile: float = 0.975):
    hits = wrong = 0
    runs = []
    for d in range(draws):
        rng = np.random.default_rng(seed_base + d)
        base = HANDOVERS[handover](rng, tolerance=tol, max_runs=budget)
        rule = RULES[rule_name](start=base.start, direction=base.direction, model_slope=base.model_slope,
                                target=TARGET, tolerance=tol, max_runs=budget, max_seeds=budget,
                                **({"pass_quantile": pass_quantile} if rule_name == "pooled_line" else {}))
        share = 0.89 if noise == "shared" else 0.0  # 4 of 4.5 deg, as the test's simulator
        sim = Simulator(rng, sd_packing=share * sd, sd_run=float(np.sqrt(1 - share ** 2)) * sd, n_seeds=budget + 1)
        dec, rounds = run_refinement(rule, sim, max_rounds=200)
        ok = dec.action == CALIBRATED
        err = abs(truth(rule.setting(dec.position)) - TARGET)
        hits += ok and err <= tol
        wrong += ok and err > tol
        runs.append(sim.calls)
    r = np.asarray(runs)
    return hits, wrong, float(np.median(r)), float(np.quantile(r, 0.05)), float(np.quantile(r, 0.95))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=200)
    ap.add_argument("--seed-base", type=int, default=5000)
    ap.add_argument("--budget", type=int, default=250)
    ap.add_argument("--handover", choices=sorted(HANDOVERS), default="biased",
                    help="biased: the model's optimum ~10 deg short (the test's); accurate: within 1.5 deg, as "
                         "the default study's in YADE; reversed: biased with the direction's sign wrong")
    ap.add_argument("--rules", nargs="+", choices=sorted(RULES), default=list(RULES))
    ap.add_argument("--noise", nargs="+", choices=("shared", "independent"), default=["shared", "independent"])
    ap.add_argument("--sd", nargs="+", type=float, default=[4.5, 6.5, 9.2])
    ap.add_argument("--pass-quantile", type=float, default=0.975,
                    help="pooled_line only: the pass interval's quantile (0.975: the 95 %% two-sided interval)")
    ap.add_argument("--without-contrary-slope", action="store_true",
                    help="the rules before 2026-12-25: a slope measured against the model's sign never steers")
    a = ap.parse_args(argv)
    if a.without_contrary_slope:
        without_contrary_slope()
    print(f"draws {a.seed_base}-{a.seed_base + a.draws - 1}, budget {a.budget} runs, target {TARGET} +- 2 deg, "
          f"{a.handover} hand-over, pooled_line pass quantile {a.pass_quantile}"
          f"{', without the contrary slope' if a.without_contrary_slope else ''}\n")
    print("| noise | sd (deg) | rule | calibrated, true angle inside | calibrated, outside | runs median | runs 5-95 % |")
    print("|---|---|---|---|---|---|---|")
    for noise in a.noise:
        for sd in a.sd:
            for name in a.rules:
                h, w, m, lo, hi = study(name, noise, sd, a.draws, a.seed_base, a.budget, handover=a.handover,
                                      pass_quantile=a.pass_quantile)
                print(f"| {noise} | {sd} | {name} | {h} of {a.draws} | {w} | {m:.0f} | {lo:.0f}-{hi:.0f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
