"""The concealed-signature check (docs/diagnosis.md, "What the missed cases share"): on a kept
diagnosis, every candidate it weighed gets its signature as a calibration would leave it
(demcal.diagnose.concealed: mechanism at S_c, baseline re-tuned by the twins' secant loops on the
diagnosis' seeds), and decide (rules 1-4) runs on those instead of the plain signatures. Prints
both decisions side by side and writes OUT/result.json. An experiment: `demcal diagnose` is not
changed by it. Runs are cached in the benchmark's run cache, so a rerun pays nothing twice.

    PYTHONPATH=workflow .venv/bin/python benchmarks/concealed_signatures.py \
        docs/measurements/diagnosis-twins/cases/capillary_bridges-0.8/diagnosis-own [--jobs 1]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from redecide_kept import CACHE, ROOT, setup  # noqa: E402

OUT = ROOT / "results" / "benchmarks" / "concealed_signatures"


def _plain(x):
    import numpy as np
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    return x


def main(argv=None) -> int:
    from demcal.diagnose import diagnosis as dg
    from demcal.diagnose.concealed import S_C, concealed_signature
    from demcal.diagnose.decide import decide
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder", type=Path, help="a kept diagnosis folder (diagnosis.json beside ../recordings)")
    ap.add_argument("--mechanisms", nargs="*", help="default: the candidates the kept diagnosis weighed")
    ap.add_argument("--strength", type=float, default=S_C)
    ap.add_argument("--cache", type=Path, default=CACHE)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path)
    a = ap.parse_args(argv)
    out = a.out or OUT / a.folder.parent.name / a.folder.name
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    kept, o, s, runner, t, base, common = setup(a.folder, a.cache, out, simulate=None)
    o.jobs = a.jobs
    if common is None:
        print(f"{a.folder}: nothing located; no signature is weighed")
        return 0
    log = lambda m: print(f"concealed_signatures: {m}", flush=True)  # noqa: E731
    mechanisms = a.mechanisms or [c["name"] for c in kept["candidates"]]
    plain, psigs, pses, _ = dg.decide_with_signatures(s, runner, t, common, o, lambda m: None)
    csigs, cses, records = {}, {}, {}
    for m in mechanisms:
        before = s.counts["simulated"]
        csigs[m], cses[m], records[m] = concealed_signature(s, runner, t, m, base, log, strength=a.strength)
        records[m]["runs_simulated"] = s.counts["simulated"] - before
        log(f"{m}: concealed at " + ", ".join(f"{k} {v:.4g}" for k, v in records[m]["levels"].items())
            + (f", force_factor {records[m]['peak']['to']:.4g}" if "peak" in records[m] else "")
            + f" ({records[m]['runs_simulated']} runs simulated)")
    concealed = decide(t.residual, t.se, t.names, signatures=csigs, signature_se=cses, **common)
    by_plain = {c.name: c for c in plain.candidates}
    print(f"\n{a.folder.parent.name} ({a.folder.name}): located "
          + "; ".join(n for n, f in zip(t.names, t.flagged) if f))
    print(f"plain signatures:     {plain.verdict} ({plain.mechanism})")
    print(f"concealed signatures: {concealed.verdict} ({concealed.mechanism})")
    print("| candidate | plain dAIC | plain accepted | concealed dAIC | concealed accepted | fitted strength (x S_c secant) | why not (concealed) |")
    print("|---|---:|---|---:|---|---:|---|")
    for c in concealed.candidates:
        p = by_plain.get(c.name)
        print(f"| {c.name} | {p.d_aic:.1f} | {p.accepted} | {c.d_aic:.1f} | {c.accepted} | {c.fit.strength:.2f} | {c.why} |"
              if p else f"| {c.name} | - | - | {c.d_aic:.1f} | {c.accepted} | {c.fit.strength:.2f} | {c.why} |")
    print(concealed.summary)
    result = {"case": a.folder.parent.name, "draw": a.folder.name, "strength": a.strength, "seeds": s.seeds,
              "located": [n for n, f in zip(t.names, t.flagged) if f], "segments": t.names,
              "plain": {"verdict": plain.verdict, "mechanism": plain.mechanism, "summary": plain.summary,
                        "candidates": {c.name: {"d_aic": c.d_aic, "accepted": c.accepted, "why": c.why} for c in plain.candidates}},
              "concealed": {"verdict": concealed.verdict, "mechanism": concealed.mechanism, "summary": concealed.summary,
                            "candidates": {c.name: {"d_aic": c.d_aic, "accepted": c.accepted, "why": c.why,
                                                    "strength": c.fit.strength, "best_wins": c.best_wins}
                                           for c in concealed.candidates}},
              "signatures": {"plain": psigs, "plain_se": pses, "concealed": csigs, "concealed_se": cses},
              "records": records, "runs": dict(s.counts), "wall_s": time.time() - t0}
    (out / "result.json").write_text(json.dumps(_plain(result), indent=1))
    print(f"wrote {out / 'result.json'} ({s.counts['simulated']} runs simulated, {time.time() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
