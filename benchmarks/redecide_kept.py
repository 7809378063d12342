"""Re-decide kept diagnoses under the current decide rules from the run cache alone, simulating
nothing: what a rule change does to a verdict, before paying for the benchmark's re-make (whose
refits re-simulate). Printing, never asserting, never writing a kept file.

    PYTHONPATH=workflow .venv/bin/python benchmarks/redecide_kept.py \
        docs/measurements/diagnosis-twins/cases/hold_relaxation-0.5/diagnosis [...] \
        [--cache results/benchmarks/diagnosis_twins/cache]

Each folder holds a diagnosis.json (its seeds, levels, config and profile are read from it) and
sits beside the case's recordings/. Stages 1-3 of `demcal diagnose` are run again on cached runs:
locate, sensitivities, signatures (bounded), decide with rule 4's draws, rule 5. Skipped: the
re-simulated baseline refit of stage 2 (it can only turn the verdict into a parameter error; the
kept diagnosis says whether it did) and the refits of stage 4. When rule 5 asks for runs the cache
does not have, the rule-4 verdict is printed with what rule 5 would pay.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CACHE = ROOT / "results" / "benchmarks" / "diagnosis_twins" / "cache"


class NeedsRuns(Exception):
    pass


def refuse(*args, **kwargs):
    raise NeedsRuns("a run the cache does not hold")


def here(path: str) -> Path:
    """A path recorded by a diagnosis made in another checkout, in this one (from its config/,
    docs/ or results/ part on)."""
    p = Path(path)
    if p.exists():
        return p
    parts = p.parts
    for i, part in enumerate(parts):
        if part in ("config", "docs", "results"):
            return ROOT.joinpath(*parts[i:])
    raise SystemExit(f"{path}: recorded by the kept diagnosis, not found here")


def setup(folder: Path, cache: Path, out: Path, simulate=refuse):
    """A kept diagnosis' stages 1-2 again (locate, sensitivities) on the cache: (kept diagnosis.json,
    Options, Setup, Runner, table, baseline folders, decide's common arguments or None when nothing
    is located). simulate: refuse (default: cached runs only) or None (YADE)."""
    from demcal.diagnose import diagnosis as dg
    from demcal.diagnose import evidence as ev
    kept = json.loads((folder / "diagnosis.json").read_text())
    quiet = lambda m: None  # noqa: E731
    o = dg.Options(recordings=folder.parent / "recordings", out=out, config=here(kept["config"]),
                   profile=kept["profile"], levels=here(kept["levels_file"]), seeds=len(kept["seeds"]),
                   seed_base=kept["seeds"][0], cache=cache, jobs=2)
    s = dg.prepare(o, quiet)
    runner = dg.Runner(s, o, quiet if simulate is refuse else print, simulate)
    base = dg.baseline_folders(s, runner)
    t = ev.table(dg._located(s, base, o.alpha, quiet)[0])
    if not t.flagged.any():
        return kept, o, s, runner, t, base, None
    J, _ = dg.sensitivities(s, runner, t, base, quiet)
    held = ev.held_out_test(t)
    common = dict(baseline_sensitivity=J, baseline_lower=[p.lower for p in s.params],
                  baseline_upper=[p.upper for p in s.params], flagged=t.flagged,
                  held_out=None if held is None else t.mask(held), alpha=o.alpha)
    return kept, o, s, runner, t, base, common


def redecide(folder: Path, cache: Path) -> dict:
    from demcal.diagnose import diagnosis as dg
    from demcal.diagnose import settle
    from demcal.diagnose.decide import NO_MISMATCH, PARAMETER_ERROR, decide
    quiet = lambda m: None  # noqa: E731
    with tempfile.TemporaryDirectory() as tmp:
        kept, o, s, runner, t, base, common = setup(folder, cache, Path(tmp))
        out = {"case": folder.parent.name, "draw": folder.name, "kept": kept["verdict"], "kept_mechanism": kept["mechanism"]}
        if common is None:
            return {**out, "now": NO_MISMATCH, "mechanism": None, "note": "nothing located"}
        first = decide(t.residual, t.se, t.names, signatures={}, **common)
        if first.verdict in (NO_MISMATCH, PARAMETER_ERROR) or kept["verdict"] == PARAMETER_ERROR:
            return {**out, "now": first.verdict if first.verdict in (NO_MISMATCH, PARAMETER_ERROR) else kept["verdict"],
                    "mechanism": None, "note": "no signature weighed"}
        note = ""
        try:
            dec, *_, weighed = dg.decide_with_signatures(s, runner, t, common, o, quiet)
        except NeedsRuns:
            rounds = settle.SETTLE_ROUNDS
            settle.SETTLE_ROUNDS = 0  # rule 4 alone, to say what rule 5 would start from
            try:
                dec, *_, weighed = dg.decide_with_signatures(s, runner, t, common, o, quiet)
            finally:
                settle.SETTLE_ROUNDS = rounds
            note = f"rule 5 needs runs the cache lacks ({dec.noisiest and dec.noisiest[0]}'s signature at more seeds)"
        cands = [(c.name, round(c.d_aic, 1), c.accepted, c.best_wins, c.why) for c in dec.candidates]
        return {**out, "now": dec.verdict, "mechanism": dec.mechanism, "settled": weighed["settled"],
                "candidates": cands, "note": note, "summary": dec.summary,
                "runs_simulated": s.counts["simulated"]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folders", nargs="+", type=Path)
    ap.add_argument("--cache", type=Path, default=CACHE)
    a = ap.parse_args(argv)
    np.set_printoptions(precision=3)
    for f in a.folders:
        try:
            r = redecide(f, a.cache)
        except NeedsRuns:
            print(f"{f.parent.name} ({f.name}): its stages 1-3 need runs the cache does not hold (a full re-make's job)")
            continue
        print(f"{r['case']} ({r['draw']}): kept {r['kept']} ({r['kept_mechanism']}) -> now {r['now']} ({r['mechanism']})"
              + (f"; {r['note']}" if r.get("note") else ""))
        for c in r.get("candidates", []):
            print(f"    {c[0]}: dAIC {c[1]}, accepted {c[2]}, best wins in draws {c[3]}" + (f"; {c[4]}" if c[4] else ""))
        for x in r.get("settled") or []:
            print(f"    rule 5: {x['mechanism']} on {x['kind']}: {x['before']['signature']:.4g} (se {x['before']['se']:.2g})"
                  f" -> {x['after']['signature']:.4g} (se {x['after']['se']:.2g}), {x['before']['verdict']} -> "
                  f"{x['after']['verdict']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
