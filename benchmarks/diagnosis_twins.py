"""The diagnosis run blind on concealed-effect twins (issue 16's benchmark): for every case, a twin
made in YADE (`demcal twin`: hidden mechanism at strength S, concealed from the headline numbers,
truth kept apart), then `demcal diagnose` on its recordings folder, and a table of what it named.

    .venv/bin/python benchmarks/diagnosis_twins.py [--cases ID ...] [--out DIR] [--jobs 2] [--seeds 3]
    .venv/bin/python benchmarks/diagnosis_twins.py --list
    .venv/bin/python benchmarks/diagnosis_twins.py --table-only      # the table of the finished cases
    .venv/bin/python benchmarks/diagnosis_twins.py --own-seeds ...   # each case its own diagnosis seeds

Cases (CASES below): the six library mechanisms at two strengths each, three null twins (the
baseline model through the same measurement) and effects outside the library (particle-wall
friction up, particle-wall adhesion up). A finished twin (its truth file) and a finished diagnosis (its diagnosis.json) are
reused, so the benchmark resumes where it stopped; every diagnosis shares one run cache
(DIR/cache), so the baseline, its sensitivities and the signatures are paid once.
The diagnosis never sees the truth: it gets the recordings folder only; the table joins them after.

Diagnosis seeds: by default every case is diagnosed on the same seeds (101, 102, ...), so the
baseline and the signatures are paid once, but every case is compared with ONE simulated draw and
the cases are not independent checks (docs/diagnosis.md, "Which pile bands": that draw was an
extreme one). `--own-seeds` diagnoses each case on seeds of its own (OWN_SEED_BASE + 100 x the
twin's seed: apart from the twins' 20000 + 100 N block and the calibration's), into
cases/CASE/diagnosis-own and table-own.{md,csv}: each case then pays its own baseline (~5 min on
2 cores) and, when something is flagged, its own signatures. `--seeds N` other than 3 writes
beside the 3-seed outputs (cases/CASE/diagnosis[-own]-sN, table[-own]-sN). `--mats 5` records
every case with 5 mats instead of 3 (the twin's runs reused from its work folder, 2 mats added) as
the case CASE-mats5, counted in tables ending -mats5.

Sessions start on a bare machine, so what is dear is kept in the repository (--keep, default
KEPT below): each finished case's twin (recordings folder, truth, times) and diagnosis outputs, and
the shared run cache packed small (`demcal cache pack`: result.json and the curves/particles a
diagnosis reads, nothing else). A new run starts from them: twins are not made again, and the
cache is unpacked first (runs of other simulation code or another math path are left out and
simulated again), so its diagnoses are warm. `--no-keep` runs from scratch.

Prints one row per case (true mechanism, strength, named, verdict, located segments, flagged misfit
before/after, wall and CPU seconds of twin and diagnosis) and the totals the issue asks for:
identification accuracy, false claims on null cases, the out-of-library verdict, the misfit
reduction on correctly named cases, CPU seconds per diagnosis. Writes DIR/table.csv, DIR/table.md.
"""
from __future__ import annotations

import argparse
import json
import resource
import shutil
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "config" / "config.yaml"
LEVELS = ROOT / "docs" / "measurements" / "2026-12-16-locate" / "levels.json"  # the default study's calibration
PROFILE = "tiny"
KEPT = ROOT / "docs" / "measurements" / "diagnosis-twins"  # committed twins, diagnoses and packed run cache
ARCHIVE = "run_cache"  # demcal cache pack's folder: one tar.xz per setting
DIAGNOSIS_FILES = ("diagnosis.json", "summary.txt")
OWN_SEED_BASE = 30000


class Draw:
    """Which simulated seeds a case's diagnosis uses, and where its outputs go."""

    def __init__(self, own: bool, seeds: int = 3, mats: int = 3):
        self.own = own
        # 3 seeds (the first benchmark's) keep the plain names; other counts get their own folders, so
        # a diagnosis with more seeds sits beside the 3-seed one instead of replacing it
        tail = "" if seeds == 3 else f"-s{seeds}"
        self.folder = ("diagnosis-own" if own else "diagnosis") + tail
        self.table = ("table-own" if own else "table") + tail + ("" if mats == 3 else f"-mats{mats}")
        self.mats = mats
        self.prefix = ("own_" if own else "") + (f"s{seeds}_" if tail else "")  # of the diagnosis' keys in times.json

    def seed_args(self, case: str) -> list[str]:
        return ["--seed-base", str(OWN_SEED_BASE + 100 * CASES[case][2])] if self.own else []


SHARED = Draw(False)
# cases whose twin runs are kept too (packed, ~0.8 MB each): benchmarks/corrupted_recordings.py
# measures these twins again through other instruments, which needs the runs, not the recordings
TWIN_RUNS_KEPT = ("hold_relaxation-0.8", "capillary_bridges-0.8")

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
# Recording-design variants (not counted in the totals): the same twin (its runs shared) recorded
# with 5 mats instead of 3. capillary_bridges-0.8's hold decay was 9.3 se off on 2.5 Welch df from
# 3 + 3 values, not flagged among 25 tests; its diagnosis said 4-5 replicates a side would resolve
# it (2026-12-21). Case id -> (base case, extra `demcal twin` options).
VARIANTS = {"capillary_bridges-0.8-mats5": ("capillary_bridges-0.8", ["--mats", "5"])}
LEGACY_VARIANTS = tuple(VARIANTS)  # listed (not counted) in the 3-mat tables, as before
BASE_CASES = tuple(CASES)
# `--mats 5`: the whole benchmark with 5 recorded mats (2026-12-22), every case (nulls included) as
# its 5-mat variant, counted in its own tables (table*-mats5)
for _base in BASE_CASES:
    VARIANTS.setdefault(f"{_base}-mats5", (_base, ["--mats", "5"]))
for _v, (_base, _) in VARIANTS.items():
    CASES[_v] = CASES[_base]


def design_case(case: str, mats: int) -> str:
    """The case id under a recording design: the base case for 3 mats, its variant otherwise."""
    return case if mats == 3 or case in VARIANTS else f"{case}-mats{mats}"


def table_cases(mats: int) -> tuple[list[str], set[str]]:
    """(rows of a design's table, the rows its totals count)."""
    if mats == 3:
        return [*BASE_CASES, *LEGACY_VARIANTS], set(BASE_CASES)
    rows = [design_case(c, mats) for c in BASE_CASES]
    return rows, set(rows)
COLUMNS = ["case", "true", "strength", "concealed", "named", "verdict", "correct", "located", "misfit_flagged_before",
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


def restore(kept: Path, out: Path, log, cache: bool = True) -> None:
    """Start OUT from the kept folder: the twins (never made twice) and the packed run cache."""
    from demcal.diagnose.run_archive import unpack
    for truth in sorted((kept / "truth").glob("*.json")):
        case = truth.stem
        rec, dst = kept / "cases" / case / "recordings", out / "cases" / case
        if (out / "truth" / truth.name).is_file() or not rec.is_dir():
            continue
        shutil.copytree(rec, dst / "recordings", dirs_exist_ok=True)
        if (kept / "cases" / case / "times.json").is_file():
            times = json.loads((kept / "cases" / case / "times.json").read_text())
            twin_only = {k: v for k, v in times.items() if k.startswith("twin_")}
            (dst / "times.json").write_text(json.dumps(twin_only, indent=1))
        (out / "truth").mkdir(parents=True, exist_ok=True)
        shutil.copyfile(truth, out / "truth" / truth.name)  # last: marks the twin finished
        log(f"{case}: twin restored from {kept}")
    _restore_diagnoses(kept, out)
    if cache and (kept / ARCHIVE).is_dir():
        unpack(kept / ARCHIVE, out / "cache", log=log)
    for folder in sorted((kept / "twin_runs").glob("*")):
        unpack(folder, out / "truth" / f"{folder.name}_work", log=log)


def _restore_diagnoses(kept: Path, out: Path) -> None:
    """The kept diagnoses and their times, where OUT has none: a finished one is then not made
    again, and one made under an older locate rule is made again with its first time counted
    (run_case); without them every kept verdict would be re-made as if new, timed warm."""
    for src in sorted((kept / "cases").glob("*")):
        dst = out / "cases" / src.name
        if not (dst / "recordings").is_dir():
            continue  # its twin was not restored (or not finished): nothing to diagnose yet
        for folder in sorted(src.glob("diagnosis*")):
            if folder.is_dir() and not (dst / folder.name).exists():
                shutil.copytree(folder, dst / folder.name)
        if (src / "times.json").is_file():
            times = json.loads((dst / "times.json").read_text()) if (dst / "times.json").is_file() else {}
            for k, v in json.loads((src / "times.json").read_text()).items():
                times.setdefault(k, v)
            (dst / "times.json").write_text(json.dumps(times, indent=1))


def keep(case: str, out: Path, kept: Path, code_commit: str | None, log, draw: Draw = SHARED,
         cache: bool = True) -> None:
    """Copy a finished case into the kept folder and repack the shared run cache there."""
    from demcal.diagnose.run_archive import pack
    src, dst = out / "cases" / case, kept / "cases" / case
    if (src / "recordings").is_dir():
        shutil.copytree(src / "recordings", dst / "recordings", dirs_exist_ok=True)
    for name in DIAGNOSIS_FILES:
        if (src / draw.folder / name).is_file():
            (dst / draw.folder).mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src / draw.folder / name, dst / draw.folder / name)
    if (src / "times.json").is_file():  # merged: the kept file may hold another draw's diagnosis times
        times = json.loads((dst / "times.json").read_text()) if (dst / "times.json").is_file() else {}
        times.update(json.loads((src / "times.json").read_text()))
        (dst / "times.json").write_text(json.dumps(times, indent=1))
    (kept / "truth").mkdir(parents=True, exist_ok=True)
    shutil.copyfile(out / "truth" / f"{case}.json", kept / "truth" / f"{case}.json")
    work = VARIANTS[case][0] if case in VARIANTS else case  # a variant adds its runs to its base's
    if work in TWIN_RUNS_KEPT and (out / "truth" / f"{work}_work").is_dir():
        pack(out / "truth" / f"{work}_work", kept / "twin_runs" / work, code_commit=code_commit, repo=ROOT,
             note=f"demcal twin's runs of {work}")
    if cache and (out / "cache").is_dir():
        m = pack(out / "cache", kept / ARCHIVE, code_commit=code_commit, repo=ROOT,
                 note="benchmarks/diagnosis_twins.py shared cache (tiny, config/config.yaml at the 2026-12-16 levels)")
        log(f"{case}: kept in {kept}; {m['runs']} runs packed in {kept / ARCHIVE}")


def run_case(case: str, out: Path, jobs: int, seeds: int, log, draw: Draw = SHARED, diagnose: bool = True) -> dict:
    mech, strength, seed = CASES[case]
    folder, truth = out / "cases" / case, out / "truth" / f"{case}.json"
    rec, diag = folder / "recordings", folder / draw.folder
    times = json.loads((folder / "times.json").read_text()) if (folder / "times.json").is_file() else {}
    failed = folder / "failed.json"
    if failed.is_file():
        failed.unlink()  # tried again
    if not truth.is_file():
        argv = ["twin", "--config", str(CONFIG), "--profile", PROFILE, "--mechanism", mech, "--seed", str(seed),
                "--levels", str(LEVELS), "--out", str(rec), "--truth", str(truth), "--jobs", str(jobs)]
        if mech != "none":
            argv += ["--strength", str(strength)]
        if case in VARIANTS:  # the base case's runs, more replicates recorded
            base, extra = VARIANTS[case]
            argv += [*extra, "--work", str(out / "truth" / f"{base}_work")]
        try:
            times["twin_wall_s"], times["twin_cpu_s"] = _timed(argv, log)
        except SystemExit as exc:  # one case failing does not stop the others: the table says it
            return _failed(folder, "twin", str(exc), log)
    if not diagnose:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "times.json").write_text(json.dumps(times, indent=1))
        return None
    stale = _made_under_another_rule(diag / "diagnosis.json")
    if stale:  # a locate rule change can change the verdict: the diagnosis again, on its cached runs
        log(f"{case}: its {draw.folder} was made under another rule ({stale}); diagnosing again")
        shutil.rmtree(diag)
    if not (diag / "diagnosis.json").is_file():
        before = [times.get(draw.prefix + k, 0.0) if stale else 0.0 for k in ("diagnosis_wall_s", "diagnosis_cpu_s")]
        try:
            # after a rule change the time is the sum of both diagnoses: the second one is warm
            # with the first one's runs, so alone it would understate what the verdict cost
            wall, cpu = _timed(
                ["diagnose", "--recordings", str(rec), "--out", str(diag), "--config", str(CONFIG), "--profile",
                 PROFILE, "--levels", str(LEVELS), "--seeds", str(seeds), "--cache", str(out / "cache"), "--jobs",
                 str(jobs), *draw.seed_args(case)], log)
            times[draw.prefix + "diagnosis_wall_s"] = before[0] + wall
            times[draw.prefix + "diagnosis_cpu_s"] = before[1] + cpu
        except SystemExit as exc:
            return _failed(folder, "diagnosis", str(exc), log)
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "times.json").write_text(json.dumps(times, indent=1))
    return row(case, out, draw)


# verdicts that rest on decide's rule 4 (the candidates weighed); the others never reach it
WEIGHED = ("named", "tie", "unexplained")


def _made_under_another_rule(path: Path) -> str | None:
    """The locate rule, or for a verdict that weighed candidates the decide rule (for a tie, also
    rule 5's), a finished diagnosis was made under, when it is not the current one."""
    from demcal.diagnose.decide import RULE as DECIDE
    from demcal.diagnose.locate import EARLIER, RULE
    from demcal.diagnose.settle import RULE as SETTLE
    if not path.is_file():
        return None
    d = json.loads(path.read_text())
    made = d.get("locate_rule", "Holm over every test, until 2026-12-24")
    if made != RULE:
        return EARLIER.get(made, made)
    decided = d.get("decide_rule", "rule 4 on dAIC alone, until 2026-12-24")
    if d.get("verdict") in WEIGHED and decided != DECIDE:
        return decided
    settled = d.get("settle_rule", "no rule 5, until 2026-12-24")  # rule 5 acts on ties only
    return settled if d.get("verdict") == "tie" and settled != SETTLE else None


def _stale_label(path: Path) -> str:
    """' (the old rule)' after a verdict the current rules have not remade yet."""
    stale = _made_under_another_rule(path)
    return f" ({stale.split(', until')[0]})" if stale else ""


def _failed(folder: Path, stage: str, error: str, log) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "failed.json").write_text(json.dumps({"stage": stage, "error": error}, indent=1))
    log(f"{folder.name}: the {stage} failed ({error}); its log is above; going on with the next case")


def concealed(truth: dict) -> str:
    """'yes' when the twin's re-tuning brought every headline number back within its seed noise;
    otherwise which did not, and by how much (the effect is then visible in the headline itself: not
    a concealed case, whatever the diagnosis says)."""
    missed = [f"{k} {v['gap']:+.3g} +- {v['se']:.2g}" for k, v in (truth.get("concealment") or {}).items()
              if isinstance(v, dict) and "converged" in v and not v["converged"]]
    return "no: " + ", ".join(missed) if missed else "yes"


def row(case: str, out: Path, draw: Draw = SHARED) -> dict | None:
    folder = out / "cases" / case
    path = folder / draw.folder / "diagnosis.json"
    if (folder / "failed.json").is_file() and not path.is_file():
        f = json.loads((folder / "failed.json").read_text())
        mech, strength, _ = CASES[case]
        return {**dict.fromkeys(COLUMNS), "case": case, "strength": strength, "correct": False, "located": "-",
                "true": mech + (" (outside the library)" if case.startswith("outside") else ""),
                "verdict": f"failed: {f['stage']}"}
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
            "strength": truth["strength"], "concealed": concealed(truth), "named": d["mechanism"], "correct": correct,
            # a verdict the current locate or decide rule has not remade yet says so (both changed 2026-12-24)
            "verdict": d["verdict"] + _stale_label(path),
            "located": "; ".join(f"{r['test']}: {r['segment']}" for r in d["located"]) or "-",
            "misfit_flagged_before": before, "misfit_flagged_after": after,
            "reduction": (1 - after / before) if after is not None and before > 0 else None,
            **{k: times.get(k) for k in ("twin_wall_s", "twin_cpu_s")},
            **{k: times.get(draw.prefix + k) for k in ("diagnosis_wall_s", "diagnosis_cpu_s")},
            "runs_simulated": d["runs"]["simulated"], "runs_cached": d["runs"]["cached"]}


def totals(rows: list[dict], counted: set[str] | None = None) -> list[str]:
    counted = set(BASE_CASES) if counted is None else counted
    variants = [r for r in rows if r["case"] not in counted]
    rows = [r for r in rows if r["case"] in counted]
    inlib = [r for r in rows if r["true"] not in ("none",) and "outside" not in r["true"]]
    nulls = [r for r in rows if r["true"] == "none"]
    outside = [r for r in rows if "outside" in r["true"]]
    named_ok = [r for r in inlib if r["correct"]]
    halved = [r for r in named_ok if r["reduction"] is not None and r["reduction"] >= 0.5]
    failed = [r["case"] for r in rows if str(r["verdict"]).startswith("failed")]
    cpu = [r["diagnosis_cpu_s"] for r in rows if r["diagnosis_cpu_s"] is not None]
    return [
        f"identification: {len(named_ok)} of {len(inlib)} concealed in-library cases named right",
        f"false claims on null cases: {sum(not r['correct'] for r in nulls)} of {len(nulls)}",
        "outside the library: " + (", ".join(f"{r['case']} -> {r['verdict']}" for r in outside) or "not run"),
        f"flagged misfit at least halved after the refit: {len(halved)} of {len(named_ok)} correctly named cases",
        "CPU seconds per diagnosis (YADE children, this process' own time not counted): "
        + (f"median {sorted(cpu)[len(cpu) // 2]:.0f}, range {min(cpu):.0f}-{max(cpu):.0f} over {len(cpu)}" if cpu else "-"),
        "failed (counted as wrong): " + (", ".join(failed) or "none"),
        "twins whose re-tuning did not conceal a headline number (counted as they are): "
        + (", ".join(f"{r['case']} ({r['concealed'][4:]})" for r in rows if (r.get("concealed") or "yes").startswith("no"))
           or "none"),
        "recording-design variants (not counted above): "
        + (", ".join(f"{r['case']} -> {r['verdict']}" + (f" ({r['named']})" if r["named"] else "") for r in variants)
           or "none"),
    ]


def write_table(out: Path, draw: Draw = SHARED) -> str:
    import pandas as pd
    cases, counted = table_cases(draw.mats)
    rows = [r for c in cases if (r := row(c, out, draw))]
    df = pd.DataFrame(rows, columns=COLUMNS)
    df.to_csv(out / f"{draw.table}.csv", index=False, float_format="%.4g")
    text = (df.to_markdown(index=False, floatfmt=".3g") + "\n\n"
            + "\n".join(f"- {t}" for t in totals(rows, counted)) + "\n")
    (out / f"{draw.table}.md").write_text(text)
    return text


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", choices=sorted(CASES), default=None, help="cases to run (default all)")
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "diagnosis_twins"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3, help="diagnosis seeds per setting (default 3)")
    ap.add_argument("--mats", type=int, default=3, choices=[3, 5],
                    help="recorded mats per case (default 3); 5 runs every case as its CASE-mats5 variant "
                         "(the twin's runs reused, 2 mats added) into tables *-mats5")
    ap.add_argument("--own-seeds", action="store_true",
                    help="diagnose each case on seeds of its own (module docstring); outputs diagnosis-own, table-own")
    ap.add_argument("--twins-only", action="store_true",
                    help="make (and keep) the cases' twins, no diagnosis; the shared run cache is neither "
                         "unpacked nor repacked, so it can run beside a diagnosing run of the benchmark")
    ap.add_argument("--list", action="store_true", help="print the cases and exit")
    ap.add_argument("--table-only", action="store_true", help="table of the finished cases, no simulation")
    ap.add_argument("--keep", default=str(KEPT), help=f"committed folder to start from and add finished cases to "
                                                      f"(default {KEPT.relative_to(ROOT)})")
    ap.add_argument("--no-keep", action="store_true", help="neither start from nor add to the kept folder")
    ap.add_argument("--code-commit", default=None,
                    help="commit the cache's runs were made from, for runs that do not record their code "
                         "(made before 2026-12-21; see demcal cache pack)")
    a = ap.parse_args(argv)
    if a.list:
        for k, v in CASES.items():
            print(k, *v)
        return 0
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    draw = Draw(a.own_seeds, a.seeds, a.mats)

    def log(msg):
        sys.stderr.write(f"diagnosis_twins: {msg}\n")
        sys.stderr.flush()

    if not a.table_only:
        # before any case or the kept folder is touched: without YADE every case would fail one by
        # one and the kept tables be rewritten with failures (seen 2026-12-24 on a bare machine)
        from demcal.errors import UserError
        from demcal.sim.yade_runner import yade_pythonpath
        try:
            yade_pythonpath()
        except UserError as e:
            log(f"error: {e}")
            return 2
    kept = None if a.no_keep else Path(a.keep)
    if kept is not None and not a.table_only:
        restore(kept, out, log, cache=not a.twins_only)
    if not a.table_only:
        for case in [design_case(c, a.mats) for c in (a.cases or BASE_CASES)]:
            run_case(case, out, a.jobs, a.seeds, log, draw, diagnose=not a.twins_only)
            if kept is not None and (out / "truth" / f"{case}.json").is_file():
                keep(case, out, kept, a.code_commit, log, draw, cache=not a.twins_only)
            print(write_table(out, draw), flush=True)
    text = write_table(out, draw)
    if kept is not None and not a.table_only:
        for name in (f"{draw.table}.md", f"{draw.table}.csv"):
            shutil.copyfile(out / name, kept / name)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
