"""The diagnosis run blind on concealed-effect twins (issue 16's benchmark): for every case, a twin
made in YADE (`demcal twin`: hidden mechanism at strength S, concealed from the headline numbers,
truth kept apart), then `demcal diagnose` on its recordings folder, and a table of what it named.

    .venv/bin/python benchmarks/diagnosis_twins.py [--cases ID ...] [--out DIR] [--jobs 2] [--seeds 3]
    .venv/bin/python benchmarks/diagnosis_twins.py --list
    .venv/bin/python benchmarks/diagnosis_twins.py --table-only      # the table of the finished cases

Cases (CASES below): the six library mechanisms at two strengths each, three null twins (the
baseline model through the same measurement) and effects outside the library (particle-wall
friction up, particle-wall adhesion up). A finished twin (its truth file) and a finished diagnosis (its diagnosis.json) are
reused, so the benchmark resumes where it stopped; every diagnosis shares one run cache
(DIR/cache), so the baseline, its sensitivities and the signatures are paid once.
The diagnosis never sees the truth: it gets the recordings folder only; the table joins them after.

Prints one row per case (true mechanism, strength, named, verdict, located segments, flagged misfit
before/after, wall and CPU seconds of twin and diagnosis) and the totals the issue asks for:
identification accuracy, false claims on null cases, the out-of-library verdict, the misfit
reduction on correctly named cases, CPU seconds per diagnosis. Writes DIR/table.csv, DIR/table.md.
"""
from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
LEVELS = ROOT / "docs" / "measurements" / "2026-12-16-locate" / "levels.json"  # the default study's calibration
PROFILE = "tiny"

# id -> (mechanism, strength, twin seed). Seeds pick disjoint blocks (demcal twin: 20000 + 100 N).
CASES = {
    "null-1": ("none", 0.0, 1), "null-2": ("none", 0.0, 2), "null-3": ("none", 0.0, 6),
    "hold_relaxation-0.8": ("hold_relaxation", 0.8, 3), "hold_relaxation-0.5": ("hold_relaxation", 0.5, 13),
    "compaction_bonds-0.8": ("compaction_bonds", 0.8, 4), "compaction_bonds-0.5": ("compaction_bonds", 0.5, 14),
    "agglomerates-0.8": ("agglomerates", 0.8, 5), "agglomerates-0.5": ("agglomerates", 0.5, 15),
    "consolidation_adhesion-0.8": ("consolidation_adhesion", 0.8, 7),
    "consolidation_adhesion-0.5": ("consolidation_adhesion", 0.5, 17),
    "particle_shape-0.8": ("particle_shape", 0.8, 8), "particle_shape-0.5": ("particle_shape", 0.5, 18),
    "capillary_bridges-0.8": ("capillary_bridges", 0.8, 9), "capillary_bridges-0.5": ("capillary_bridges", 0.5, 19),
    "outside-wall_friction-0.8": ("wall_friction", 0.8, 10),
    # wall_friction moved nothing beyond the noise (2026-12-16): the case the verdict needs is one the
    # recordings see; wall_friction stays in the table with its result
    "outside-wall_adhesion-0.8": ("wall_adhesion", 0.8, 11),
}
COLUMNS = ["case", "true", "strength", "named", "verdict", "correct", "located", "misfit_flagged_before",
           "misfit_flagged_after", "reduction", "twin_wall_s", "twin_cpu_s", "diagnosis_wall_s", "diagnosis_cpu_s",
           "runs_simulated", "runs_cached"]


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _timed(argv: list[str], log) -> tuple[float, float]:
    """Run a demcal command in this process (its YADE runs are child processes: their CPU counts)."""
    from demcal.cli import main
    t0, c0 = time.time(), _children_cpu()
    log("demcal " + " ".join(argv))
    rc = main(argv)
    if rc != 0:
        raise SystemExit(f"demcal {argv[0]} failed (exit {rc})")
    return time.time() - t0, _children_cpu() - c0


def run_case(case: str, out: Path, jobs: int, seeds: int, log) -> dict:
    mech, strength, seed = CASES[case]
    folder, truth = out / "cases" / case, out / "truth" / f"{case}.json"
    rec, diag = folder / "recordings", folder / "diagnosis"
    times = json.loads((folder / "times.json").read_text()) if (folder / "times.json").is_file() else {}
    if not truth.is_file():
        argv = ["twin", "--config", str(CONFIG), "--profile", PROFILE, "--mechanism", mech, "--seed", str(seed),
                "--levels", str(LEVELS), "--out", str(rec), "--truth", str(truth), "--jobs", str(jobs)]
        if mech != "none":
            argv += ["--strength", str(strength)]
        times["twin_wall_s"], times["twin_cpu_s"] = _timed(argv, log)
    if not (diag / "diagnosis.json").is_file():
        times["diagnosis_wall_s"], times["diagnosis_cpu_s"] = _timed(
            ["diagnose", "--recordings", str(rec), "--out", str(diag), "--config", str(CONFIG), "--profile", PROFILE,
             "--levels", str(LEVELS), "--seeds", str(seeds), "--cache", str(out / "cache"), "--jobs", str(jobs)], log)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "times.json").write_text(json.dumps(times, indent=1))
    return row(case, out)


def row(case: str, out: Path) -> dict | None:
    folder = out / "cases" / case
    path = folder / "diagnosis" / "diagnosis.json"
    if not path.is_file():
        return None
    d = json.loads(path.read_text())
    truth = json.loads((out / "truth" / f"{case}.json").read_text())
    times = json.loads((folder / "times.json").read_text()) if (folder / "times.json").is_file() else {}
    true = truth["mechanism"]
    if true == "none":
        correct = d["mechanism"] is None
    elif truth.get("outside_library"):
        correct = d["mechanism"] == "unexplained"
    else:
        correct = d["mechanism"] == true
    before = d["fit_before"]["flagged"]
    after = (d.get("fit_after") or {}).get("flagged")
    return {"case": case, "true": true + (" (outside the library)" if truth.get("outside_library") else ""),
            "strength": truth["strength"], "named": d["mechanism"], "verdict": d["verdict"], "correct": correct,
            "located": "; ".join(f"{r['test']}: {r['segment']}" for r in d["located"]) or "-",
            "misfit_flagged_before": before, "misfit_flagged_after": after,
            "reduction": (1 - after / before) if after is not None and before > 0 else None,
            **{k: times.get(k) for k in ("twin_wall_s", "twin_cpu_s", "diagnosis_wall_s", "diagnosis_cpu_s")},
            "runs_simulated": d["runs"]["simulated"], "runs_cached": d["runs"]["cached"]}


def totals(rows: list[dict]) -> list[str]:
    inlib = [r for r in rows if r["true"] not in ("none",) and "outside" not in r["true"]]
    nulls = [r for r in rows if r["true"] == "none"]
    outside = [r for r in rows if "outside" in r["true"]]
    named_ok = [r for r in inlib if r["correct"]]
    halved = [r for r in named_ok if r["reduction"] is not None and r["reduction"] >= 0.5]
    cpu = [r["diagnosis_cpu_s"] for r in rows if r["diagnosis_cpu_s"] is not None]
    return [
        f"identification: {len(named_ok)} of {len(inlib)} concealed in-library cases named right",
        f"false claims on null cases: {sum(not r['correct'] for r in nulls)} of {len(nulls)}",
        "outside the library: " + (", ".join(f"{r['case']} -> {r['verdict']}" for r in outside) or "not run"),
        f"flagged misfit at least halved after the refit: {len(halved)} of {len(named_ok)} correctly named cases",
        "CPU seconds per diagnosis (YADE children, this process' own time not counted): "
        + (f"median {sorted(cpu)[len(cpu) // 2]:.0f}, range {min(cpu):.0f}-{max(cpu):.0f} over {len(cpu)}" if cpu else "-"),
    ]


def write_table(rows: list[dict], out: Path) -> str:
    import pandas as pd
    df = pd.DataFrame(rows, columns=COLUMNS)
    df.to_csv(out / "table.csv", index=False, float_format="%.4g")
    text = df.to_markdown(index=False, floatfmt=".3g") + "\n\n" + "\n".join(f"- {t}" for t in totals(rows)) + "\n"
    (out / "table.md").write_text(text)
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", choices=sorted(CASES), default=None, help="cases to run (default all)")
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "diagnosis_twins"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3, help="diagnosis seeds per setting (default 3)")
    ap.add_argument("--list", action="store_true", help="print the cases and exit")
    ap.add_argument("--table-only", action="store_true", help="table of the finished cases, no simulation")
    a = ap.parse_args(argv)
    if a.list:
        for k, v in CASES.items():
            print(k, *v)
        return 0
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)

    def log(msg):
        sys.stderr.write(f"diagnosis_twins: {msg}\n")
        sys.stderr.flush()

    if not a.table_only:
        for case in a.cases or CASES:
            run_case(case, out, a.jobs, a.seeds, log)
            print(write_table([r for c in CASES if (r := row(c, out))], out), flush=True)
    print(write_table([r for c in CASES if (r := row(c, out))], out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
