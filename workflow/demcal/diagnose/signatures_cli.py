"""`demcal signatures`: each candidate mechanism's signature, measured by simulation and cached.

    demcal signatures --config FILE --profile NAME --levels FILE --seeds N --out DIR
                      [--mechanisms NAME ...] [--tests repose bending] [--seed-base S] [--no-simulate]

Runs and signatures are cached under DIR (demcal.diagnose.signatures); a second call with the
same inputs simulates nothing. Writes DIR/signatures.csv (one row per mechanism x segment),
DIR/expected.csv (each documented direction against the measured one) and DIR/signatures.md
(segment x mechanism, cells 'effect (z)', with the seed noise; then the directions' table).
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.errors import UserError

CSV_COLUMNS = ["mechanism", "test", "segment", "unit", "parameter", "parameter_change", "n", "off_mean", "on_mean",
               "difference", "se", "noise", "z", "t", "per_unit", "direction"]


def add_arguments(p):
    from demcal.diagnose.signatures import SETTINGS
    p.add_argument("--config", default="config/config.yaml", help="study config (the baseline: mechanisms off)")
    p.add_argument("--profile", required=True, help="fidelity profile of the simulations")
    p.add_argument("--levels", default=None, help="JSON file whose 'calibrated' mapping gives the factor levels")
    p.add_argument("--seeds", type=int, required=True, help="paired seeds per side (>= 2)")
    p.add_argument("--seed-base", type=int, default=None, help="first seed (default 101, as demcal locate)")
    p.add_argument("--out", required=True, help="cache and output folder")
    p.add_argument("--mechanisms", nargs="+", choices=sorted(SETTINGS), default=None, help="default: all six")
    p.add_argument("--tests", nargs="+", choices=("repose", "bending"), default=None,
                   help="only these tests (default: every test a mechanism acts on)")
    p.add_argument("--no-simulate", action="store_true", help="use cached runs only; leave out what is missing")


def _fmt(x: float) -> str:
    return f"{x:.3g}" if np.isfinite(x) else ("nan" if np.isnan(x) else ("inf" if x > 0 else "-inf"))


def t_crit(n: int, alpha: float = 0.05) -> float:
    from scipy.stats import t
    return float(t.ppf(1 - alpha / 2, n - 1))


def _noise(values: pd.Series) -> str:
    lo, hi = values.min(), values.max()
    return _fmt(lo) if hi <= 1.05 * lo else f"{_fmt(lo)}-{_fmt(hi)}"


def table_markdown(df: pd.DataFrame) -> str:
    """Rows test/segment, columns mechanism, cells 'difference (z)'; the seed noise and unit per row."""
    mechs = list(dict.fromkeys(df["mechanism"]))
    head = "| test | segment | unit | seed noise (sd) | " + " | ".join(f"`{m}`" for m in mechs) + " |"
    lines = [head, "|" + "---|" * (4 + len(mechs))]
    # the noise is the baseline's sd: the same runs for every mechanism; it differs between columns
    # only where a band or grid depends on both sides (the pile's grid extent, the pre-peak range):
    # then its range is shown, and each cell's z uses its own
    for (test, seg), g in df.groupby(["test", "segment"], sort=False):
        cells = []
        for m in mechs:
            r = g[g["mechanism"] == m]
            if r.empty:
                cells.append("-")
                continue
            r = r.iloc[0]
            mark = "**" if abs(r["z"]) > 2 else ""
            # dagger: the paired t test rejects 'no effect' at 5 % (two-sided, n - 1 df)
            dagger = " †" if np.isfinite(r["t"]) and abs(r["t"]) > t_crit(int(r["n"])) else ""
            cells.append(f"{mark}{_fmt(r['difference'])} ({_fmt(r['z'])}){mark}{dagger}")
        lines.append(f"| {test} | {seg} | {g['unit'].iloc[0]} | {_noise(g['noise'])} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    from demcal.config import load_config
    from demcal.diagnose.signatures import SETTINGS, measure
    from demcal.diagnose.simulate import BASE_SEED, seeds
    from demcal.sim.options import levels_file
    if args.seeds < 2:
        raise UserError(f"--seeds {args.seeds}: the seed noise needs at least 2")
    log = lambda m: print(f"demcal signatures: {m}", file=sys.stderr, flush=True)  # noqa: E731
    cfg = load_config(args.config)
    levels = levels_file(args.levels) if args.levels else {}
    seed_list = seeds(args.seeds, BASE_SEED if args.seed_base is None else args.seed_base)
    rows = []
    for m in args.mechanisms or list(SETTINGS):
        rows += measure(m, cfg, args.profile, levels, seed_list, Path(args.out), tests=args.tests,
                        simulate=not args.no_simulate, log=log)
    if not rows:
        raise UserError("no signature measured (no runs cached, and --no-simulate given)")
    df = pd.DataFrame(rows)[CSV_COLUMNS]
    out = Path(args.out)
    df.to_csv(out / "signatures.csv", index=False, float_format="%.6g")
    from demcal.diagnose.signatures import expectation_rows
    exp = pd.DataFrame(expectation_rows(rows))
    exp.to_csv(out / "expected.csv", index=False, float_format="%.6g")
    text = table_markdown(df) + "\nDocumented directions against the measured ones (z = difference / seed noise):\n\n" \
        + exp[["mechanism", "test", "segment", "expected", "difference", "z", "verdict", "why"]].to_markdown(
            index=False, floatfmt=".3g") + "\n"
    (out / "signatures.md").write_text(text)
    print(text)
    from demcal.diagnose.signatures import wall_seconds
    for m in dict.fromkeys(df["mechanism"]):
        for kind in dict.fromkeys(df.loc[df["mechanism"] == m, "test"].map({"pile": "repose"}).fillna("bending")):
            w = wall_seconds(out, m, kind, cfg, args.profile, levels, seed_list).get("on") or []
            print(f"{m} {kind}: {sum(x or 0 for x in w):.0f} s wall in {len(w)} runs with the mechanism")
    return 0
