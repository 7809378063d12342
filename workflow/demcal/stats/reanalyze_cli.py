"""`demcal reanalyze`: analyse PB / BBD run tables you already have (no simulation)."""
from __future__ import annotations

from demcal.stats import tables
from demcal.stats.reanalysis import reanalyze


def add_arguments(parser) -> None:
    parser.add_argument("--pb-runs", help="PB run table CSV (run, one column per factor, response)")
    parser.add_argument("--pb-factors", help="PB factor table CSV (factor,parameter,pair,low,high,unit)")
    parser.add_argument("--bbd-runs", help="Box-Behnken run table CSV (run, one column per factor, response)")
    parser.add_argument("--bbd-factors", help="BBD factor table CSV (factor,parameter,pair,low,center,high,unit)")
    parser.add_argument("--drop", help="comma-separated terms to drop from the full quadratic model, e.g. "
                        "X4,X4X6,X4X9,X4X10,X4^2,X6^2 or, with named factors, fs,fs:fr,fs^2 "
                        "(a*b and a**2 also accepted; default: backward elimination)")
    parser.add_argument("--target", type=float, help="target response for the optimisation (e.g. 37.36)")
    parser.add_argument("--target-half-width", type=float,
                        help="desirability band target +- this (default: the observed response range)")
    parser.add_argument("--response", default=tables.DEFAULT_RESPONSE,
                        help="response column name (default %(default)s)")
    parser.add_argument("--alpha", type=float, default=0.1, help="p to remove a term in backward elimination")
    parser.add_argument("--no-hierarchy", action="store_true", help="backward elimination ignores hierarchy")
    parser.add_argument("--starts", type=int, default=64, help="optimiser starting points")
    parser.add_argument("--seed", type=int, default=0, help="seed for the optimiser starts")
    parser.add_argument("--no-plots", action="store_true", help="numbers only, no PNG")
    parser.add_argument("--out", required=True, help="output directory")


def run(args) -> int:
    result = reanalyze(pb_runs=args.pb_runs, pb_factors=args.pb_factors, bbd_runs=args.bbd_runs,
                       bbd_factors=args.bbd_factors, drop=args.drop, target=args.target, out_dir=args.out,
                       response=args.response, alpha=args.alpha, hierarchy=not args.no_hierarchy,
                       target_half_width=args.target_half_width, n_starts=args.starts, seed=args.seed,
                       plots=not args.no_plots)
    for p in result["files"]:
        print(p)
    if result.get("note"):
        print(result["note"])
    return 0
