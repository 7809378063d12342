"""`demcal diagnose`: where the calibrated simulation misses the recordings, which physics the model
left out, that physics refitted and the fit re-simulated (docs/diagnosis.md, "Diagnosing").

    demcal diagnose --recordings DIR --out OUT --levels FILE [--config FILE] [--profile NAME]
                    [--seeds 3] [--cache DIR] [--jobs 2] [--locate-only] [--all-signatures]

Writes OUT/diagnosis.json (mismatch, located, mechanism, candidates, fit_before, fit_after,
held_out, summary), OUT/summary.txt, OUT/before/ and OUT/after/ (located rows and figures of the
baseline and of the refitted model), OUT/misfit.png. Runs are cached in --cache (default
OUT/cache): give the same folder to a second diagnosis of the same calibration and it pays only
for the refit. Every input is checked before any simulation runs.
"""
from __future__ import annotations

import sys
from pathlib import Path


def add_arguments(p):
    from demcal.diagnose.diagnosis import MECHANISMS
    p.add_argument("--recordings", required=True, help="recordings folder (recordings.yaml; docs/recordings.md)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--config", default=None, help="study config of the calibrated model (default config/config.yaml)")
    p.add_argument("--profile", default=None, help="fidelity profile of the simulations (default: the config's)")
    p.add_argument("--levels", default=None,
                   help="calibrated levels (JSON with a 'calibrated' mapping, e.g. results/calibrated/levels.json)")
    p.add_argument("--seeds", type=int, default=3, help="simulated seeds per setting (default 3)")
    p.add_argument("--seed-base", type=int, default=101, help="first seed (default 101)")
    p.add_argument("--cache", default=None, help="run and signature cache (default OUT/cache)")
    p.add_argument("--jobs", type=int, default=2, help="simulations at a time (default 2: a 2-core machine)")
    p.add_argument("--alpha", type=float, default=0.05, help="family-wise error rate (default 0.05)")
    p.add_argument("--parameters", nargs="+", default=None,
                   help="baseline parameters that may be re-tuned (default: the response-surface factors with a "
                        "calibrated level, and force_factor when a mat is compared)")
    p.add_argument("--mechanisms", nargs="+", default=None, choices=MECHANISMS,
                   help="candidate mechanisms (default: the whole library)")
    p.add_argument("--refit-steps", type=int, default=2, help="re-simulated refit steps at most (default 2)")
    p.add_argument("--locate-only", action="store_true", help="locate the mismatch only (no signatures, no refit)")
    p.add_argument("--all-signatures", action="store_true",
                   help="measure every candidate's signature on every test, also where it cannot change the verdict "
                        "(costs more; the check of the bound that leaves them out)")
    p.add_argument("--cached-only", action="store_true",
                   help="simulate nothing: stop with an error naming the first run missing from --cache (a "
                        "diagnosis re-made from kept runs, e.g. after a rule change)")


def options(args):
    from demcal.diagnose.diagnosis import Options
    path = lambda x: Path(x) if x else None  # noqa: E731
    return Options(recordings=Path(args.recordings), out=Path(args.out), config=path(args.config),
                   profile=args.profile, levels=path(args.levels), seeds=args.seeds, seed_base=args.seed_base,
                   cache=path(args.cache), jobs=args.jobs, alpha=args.alpha, parameters=args.parameters,
                   mechanisms=args.mechanisms, locate_only=args.locate_only, refit_steps=args.refit_steps,
                   all_signatures=args.all_signatures, cached_only=args.cached_only)


def log(msg: str) -> None:
    sys.stderr.write(f"demcal diagnose: {msg}\n")  # one write: runs log from 2 threads
    sys.stderr.flush()


def run(args) -> int:
    from demcal.diagnose.diagnosis import diagnose
    result = diagnose(options(args), log=log)
    print(f"mismatch: {result['mismatch']}; verdict: {result['verdict']}; mechanism: {result['mechanism']}")
    for r in result["located"]:
        print(f"  located: {r['test']}, {r['segment']} ({r['test_kind']}, adjusted p {r['p_adjusted']:.3g})")
    print(result["summary"])
    print(f"wrote {Path(args.out) / 'diagnosis.json'} ({result['runs']['simulated']} runs simulated, "
          f"{result['runs']['cached']} cached, {result['wall_time_s']:.0f} s)")
    return 0
