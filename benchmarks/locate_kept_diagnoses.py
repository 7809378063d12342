"""The located stage of every kept twins-benchmark diagnosis, recomputed from its cached baseline
runs under the correction over every test (the rule until 2026-12-24) and over Tarone's family (the
rule since): no simulation, seconds. Needs the shared run cache unpacked (any run of
benchmarks/diagnosis_twins.py does that, or `demcal cache unpack`).

    PYTHONPATH=workflow .venv/bin/python benchmarks/locate_kept_diagnoses.py [--csv OUT.csv]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from statsmodels.stats.multitest import multipletests

from demcal.diagnose.locate import RESIDUAL
from demcal.diagnose.locate_cli import located
from demcal.recordings.load import load_recordings

ROOT = Path(__file__).resolve().parents[1]
KEPT = ROOT / "docs" / "measurements" / "diagnosis-twins" / "cases"
CACHE = ROOT / "results" / "benchmarks" / "diagnosis_twins" / "cache"


def baseline_folders(d: dict) -> dict[str, list[Path]]:
    """The calibrated baseline's runs a diagnosis located with (its 'off' runs)."""
    folders: dict[str, list[Path]] = {"repose": [], "bending": []}
    if "run_folders" in d:
        for f in d["run_folders"]:
            parts = Path(f).parts
            if parts[2].startswith("off-"):
                folders[parts[1]].append(CACHE / f)
        return folders
    for kind in folders:  # diagnoses before 2026-12-21 list their seeds only
        for s in d["seeds"]:
            hits = sorted(CACHE.glob(f"runs/{kind}/off-*/{kind}/seed_{s}"))
            if len(hits) != 1:
                raise SystemExit(f"seed {s} of {kind}: {len(hits)} baseline runs in {CACHE}")
            folders[kind].append(hits[0])
    return folders


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv", default=None, help="every row of every diagnosis, both rules")
    a = ap.parse_args(argv)
    out = []
    print(f"{'case':30} {'diagnosis':18} {'nearest segment':40} {'t':>7} {'df':>5} {'adj all':>8} {'adj Tarone':>10}  "
          f"flagged all -> Tarone")
    for case in sorted(KEPT.iterdir()):
        for path in sorted(case.glob("diagnosis*/diagnosis.json")):
            d = json.loads(path.read_text())
            folders = baseline_folders(d)
            if not all(p.is_dir() for v in folders.values() for p in v):
                print(f"{case.name}: runs of {path.parent.name} not in {CACHE}", file=sys.stderr)
                continue
            rows, *_ = located(load_recordings(case / "recordings"), folders, log=lambda m: None)
            p = np.array([r["p_value"] for r in rows], float)
            ok = np.isfinite(p)
            old_flag, old_adj = np.zeros(p.size, bool), np.full(p.size, np.nan)
            old_flag[ok], old_adj[ok], _, _ = multipletests(p[ok], alpha=0.05, method="holm")
            for r, f, q in zip(rows, old_flag, old_adj):
                out.append({"case": case.name, "diagnosis": path.parent.name, **r,
                            "flagged_all_tests": bool(f), "p_adjusted_all_tests": float(q)})
            i = min((j for j, r in enumerate(rows) if r["test_kind"] == RESIDUAL and ok[j]), key=lambda j: p[j])
            r = rows[i]
            was = ", ".join(x["segment"] for x, f in zip(rows, old_flag) if f) or "-"
            now = ", ".join(x["segment"] for x in rows if x["flagged"]) or "-"
            print(f"{case.name:30} {path.parent.name:18} {r['test'] + ': ' + r['segment']:40} {r['statistic']:7.2f} "
                  f"{r['df']:5.1f} {old_adj[i]:8.3f} {r['p_adjusted']:10.3f}  {was} -> {now}")
    if a.csv:
        import pandas as pd
        pd.DataFrame(out).drop(columns=["words", "noise"], errors="ignore").to_csv(a.csv, index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
