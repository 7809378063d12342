"""What a cold diagnosis pays, with and without the bound that leaves out signatures which cannot
change the verdict (issue 16's cost target: <= 45 min cold on 2 cores). Prints, never asserts.

    .venv/bin/python benchmarks/diagnosis_cost.py [--cases hold_relaxation-0.8] [--out DIR]

For each kept twins-benchmark case (docs/measurements/diagnosis-twins), it diagnoses the case's
recordings twice from the benchmark's run cache (unpacked from the kept archives, so nothing is
simulated when the cache is complete): as `demcal diagnose` does by default, and with
`--all-signatures`. Both list the run folders their answer rests on (diagnosis.json
`run_folders`); the cost of a cold diagnosis is the sum of those runs' own times (result.json
`cpu_time_s` where the run recorded it, else its wall time on the cores it ran on), split by
stage, and the wall time on 2 cores is that sum over 2 (runs are one-thread processes, 2 at a
time; an upper bound of the parallel efficiency, the stages' batches do not always fill both).
The two answers (verdict, mechanism, strength, flagged misfit after the refit) must agree.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
import diagnosis_twins as bench  # noqa: E402  (the benchmark's case settings and kept folder)

def stage_of(folder: str) -> str:
    """runs/<kind>/<label>-<hash>/...: 'off' the baseline, 'refit-...' a refit, '<param>+' or '-' a
    sensitivity, a mechanism's name its signature."""
    label = folder.split("cache/")[-1].split("/")[2].rsplit("-", 1)[0]
    if label == "off":
        return "baseline"
    if label.startswith("refit"):
        return "refits"
    return "sensitivities" if label[-1] in "+-" else "signatures"


def run_seconds(folder: Path) -> tuple[float, str]:
    r = json.loads((folder / "result.json").read_text())
    if "cpu_time_s" in r:
        return float(r["cpu_time_s"]), "cpu"
    return float(r.get("wall_time_s") or 0.0), "wall"


def diagnose(case: str, out: Path, cache: Path, extra: list[str]) -> dict:
    """demcal diagnose on the kept case's recordings (its log goes to OUT.log)."""
    rec = bench.KEPT / "cases" / case / "recordings"
    cmd = [sys.executable, "-m", "demcal.cli", "diagnose", "--recordings", str(rec), "--out", str(out),
           "--config", str(bench.CONFIG), "--profile", bench.PROFILE, "--levels", str(bench.LEVELS), "--seeds", "3",
           "--cache", str(cache), "--jobs", "2", *extra]
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(f"{out}.log", "w") as logf:
        subprocess.run(cmd, check=True, stdout=logf, stderr=subprocess.STDOUT)
    return json.loads((out / "diagnosis.json").read_text())


def cost(d: dict, cache: Path) -> dict:
    by, kinds = {}, set()
    for f in d["run_folders"]:
        sec, kind = run_seconds(cache / f if not f.startswith("/") else Path(f))
        kinds.add(kind)
        st = stage_of(f)
        by[st] = by.get(st, 0.0) + sec
    return {"runs": len(d["run_folders"]), "seconds": sum(by.values()), "by_stage": by, "measure": "+".join(sorted(kinds))}


def answer(d: dict) -> tuple:
    top = next((c for c in d["candidates"] if c["name"] == d["mechanism"]), None)
    strength = None if top is None else round(top["parameters"]["strength"]["value"], 6)
    after = None if d["fit_after"] is None else round(d["fit_after"]["flagged"], 6)
    return d["verdict"], d["mechanism"], strength, after


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=["hold_relaxation-0.8"])
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "diagnosis_cost"))
    ap.add_argument("--cache", default=str(ROOT / "results" / "benchmarks" / "diagnosis_twins" / "cache"),
                    help="the twins benchmark's run cache (restored from the kept archives first)")
    a = ap.parse_args(argv)
    out, cache = Path(a.out), Path(a.cache)
    from demcal.diagnose.run_archive import unpack
    unpack(bench.KEPT / bench.ARCHIVE, cache, log=print)
    print("| case | signatures | answer | runs | run seconds (measure) | baseline | sensitivities | signatures | "
          "refits | wall on 2 cores (sum / 2) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for case in a.cases:
        rows = {}
        for mode, extra in (("bounded (default)", []), ("all (--all-signatures)", ["--all-signatures"])):
            d = diagnose(case, out / case / mode.split()[0], cache, extra)
            rows[mode] = (answer(d), cost(d, cache), d["runs"]["simulated"])
        for mode, (ans, c, simulated) in rows.items():
            b = c["by_stage"]
            print(f"| {case} | {mode} | {ans[0]}, {ans[1]}, strength {ans[2]}, flagged after {ans[3]} | {c['runs']}"
                  f" ({simulated} simulated now) | {c['seconds']:.0f} ({c['measure']}) | "
                  + " | ".join(f"{b.get(k, 0):.0f}" for k in ("baseline", "sensitivities", "signatures", "refits"))
                  + f" | {c['seconds'] / 2 / 60:.1f} min |")
        (a_b, c_b, _), (a_a, c_a, _) = rows.values()
        print(f"{case}: same answer: {a_b == a_a}; the bound pays {c_b['seconds'] / c_a['seconds']:.0%} of the run "
              f"seconds of every signature ({c_b['seconds']:.0f} vs {c_a['seconds']:.0f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
