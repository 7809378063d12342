"""Sequential calibration on the synthetic truth of tests/calibrate (no YADE): runs to the stop rule,
whether the handed-over setting's TRUE mean is within tolerance, the first run count at which the
emulator's best setting was truly within tolerance (an oracle number: the search found it, the
stop rule could not yet show it), and the refine stage's runs from the handed-over point to
`calibrated`. Prints, never asserts.

    PYTHONPATH=workflow .venv/bin/python benchmarks/sequential_synthetic.py [--draws 20] [--tolerances 5 2]

Truth: angle = 37 + 6 x1 - 4 x2 + 2 x1 x2 (deg, coded x in [-1, 1]^2), each run + N(0, 6^2) (the
seed spread at the tiny profile), target 37.36 deg (or --target), batch 2 (the 2 cores), stop at hit
probability 0.9, at most 80 runs. Draw k uses seed k for the design and rng seed 100 + k for the noise.
"""
from __future__ import annotations

import argparse
import time
import warnings

import numpy as np

from demcal.calibrate.refine import CALIBRATED, run_refinement
from demcal.calibrate.refine_pooled import RULES
from demcal.calibrate.sequential import fit_emulator, handover, history_of, run_sequential

TARGET, NOISE_SD = 37.36, 6.0
BOUNDS = [[-1.0, 1.0], [-1.0, 1.0]]


def truth(x):
    x1, x2 = np.asarray(x, dtype=float)
    return 37.0 + 6.0 * x1 - 4.0 * x2 + 2.0 * x1 * x2


def one_draw(k: int, tolerance: float, acquisition: str, max_runs: int, target: float = TARGET,
             threshold: float = 0.9, rule_name: str = "one_setting"):
    rng = np.random.default_rng(100 + k)
    a, rounds = run_sequential(lambda x, seed: truth(x) + rng.normal(0.0, NOISE_SD), BOUNDS, target, tolerance,
                               batch=2, seed=k, max_runs=max_runs, acquisition=acquisition,
                               threshold=threshold)
    runs = len(history_of(rounds))
    first_true = next((sum(len(r.runs) for r in rounds[: i + 1]) for i, r in enumerate(rounds)
                       if abs(truth(r.assessment["best_coded"]) - target) <= tolerance), None)
    hit = abs(truth(a["best_coded"]) - target) <= tolerance
    refine_runs, calibrated, true_err = None, False, None
    if a["stop"]:
        em = fit_emulator(history_of(rounds), BOUNDS, k + len(rounds))
        line = handover(em, a["best_coded"])
        rule = RULES[rule_name](start=np.array(line["start"]), direction=np.array(line["direction"]),
                                model_slope=line["model_slope"], target=target, tolerance=tolerance,
                                max_runs=300, max_seeds=250)

        cache: dict[tuple, float] = {}

        def simulate(x, n, first=0):
            # seeds first .. first+n-1 at x; a (setting, seed) asked again gets its finished run back
            out = []
            for i in range(first, first + n):
                key = (tuple(np.round(x, 12)), i)
                if key not in cache:
                    cache[key] = truth(x) + rng.normal(0.0, NOISE_SD)
                out.append(cache[key])
            return out

        dec, ref_rounds = run_refinement(rule, simulate, max_rounds=200)
        refine_runs = rule.runs_used(ref_rounds)
        calibrated = dec.action == CALIBRATED
        true_err = truth(rule.setting(dec.position)) - target
    return runs, bool(a["stop"]), hit, first_true, refine_runs, calibrated, true_err


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--tolerances", type=float, nargs="+", default=[5.0, 2.0])
    ap.add_argument("--acquisitions", nargs="+", default=["hit", "ei"])
    ap.add_argument("--max-runs", type=int, default=80)
    ap.add_argument("--thresholds", type=float, nargs="+", default=[0.9],
                    help="hit probability at which the search hands over (the workflow's calibration.sequential.threshold)")
    ap.add_argument("--rules", nargs="+", default=["one_setting"], choices=sorted(RULES),
                    help="the refine stage's rule (calibration.rule)")
    ap.add_argument("--target", type=float, default=TARGET,
                    help="deg; 30 puts the on-target band near the x1 = -1 edge (37.36: through the centre)")
    args = ap.parse_args(argv)
    warnings.filterwarnings("ignore")      # sklearn's bound warnings on a few-point GP
    print(f"target {args.target:g} deg, {args.draws} draws")
    print("| rule | tolerance | acquisition | threshold | draws | stopped | runs to stop: median (range) | stop point truly in tol |"
          " first truly in tol: median | refine runs after: median (range) | search + refine: median (range) |"
          " calibrated | true error at calibrated: max |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for rule, tol, acq, thr in [(r, t, a, h) for r in args.rules for t in args.tolerances for a in args.acquisitions
                                for h in args.thresholds]:
        t0 = time.process_time()
        rows = [one_draw(k, tol, acq, args.max_runs, args.target, thr, rule) for k in range(args.draws)]
        runs = [r[0] for r in rows if r[1]]
        firsts = [r[3] for r in rows if r[3] is not None]
        refs = [r[4] for r in rows if r[4] is not None]
        errs = [abs(r[6]) for r in rows if r[5]]
        total = [r[0] + r[4] for r in rows if r[4] is not None]
        print(f"| {rule} | {tol:g} | {acq} | {thr:g} | {len(rows)} | {sum(r[1] for r in rows)} | "
              f"{np.median(runs) if runs else float('nan'):g} ({min(runs, default=0)}-{max(runs, default=0)}) | "
              f"{sum(r[2] for r in rows if r[1])} of {len(runs)} | "
              f"{np.median(firsts) if firsts else float('nan'):g} | "
              f"{np.median(refs) if refs else float('nan'):g} ({min(refs, default=0)}-{max(refs, default=0)}) | "
              f"{np.median(total) if total else float('nan'):g} ({min(total, default=0)}-{max(total, default=0)}) | "
              f"{sum(r[5] for r in rows)} | {max(errs, default=float('nan')):.2f} |", flush=True)
        print(f"<!-- {time.process_time() - t0:.0f} s CPU -->", flush=True)


if __name__ == "__main__":
    main()
