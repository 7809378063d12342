"""The same diagnosis on clean and on corrupted recordings of one twin (issue 16: "gives the same
answers"), for cases of the twins benchmark (benchmarks/diagnosis_twins.py) whose twin runs exist.

    .venv/bin/python benchmarks/corrupted_recordings.py [--cases hold_relaxation-0.8 capillary_bridges-0.8]

Each case's twin is measured again from its own runs (`demcal twin --work`: nothing simulated, the
same piles and mats) through two sets of instruments:

- clean: an ideal camera (the rendered picture, PNG, square to the pile, even light), a load cell
  at 0.5 % of the peak, no displacement offset;
- corrupted: the lab camera (tilt 1-2 deg either way, lighting falling 15-35 % across the picture,
  JPEG quality 70-90: demcal.diagnose.instruments), a load cell at 1 % of the peak and a 0.1 mm
  crosshead zero error on every logged displacement.

Both are diagnosed blind with the twins benchmark's settings and run cache. The benchmark's own
recordings (lab camera, 0.5 %, no offset) are the third column. The answers compared: the verdict,
the named mechanism, the located segments, the refitted strength's interval. Prints a table and
writes OUT/corrupted/table.md; never asserts. Like the twins benchmark it starts from the kept
folder (twins, their runs, the packed cache) and adds its diagnoses and new runs to it
(KEPT/corrupted/, KEPT/run_cache/); `--no-keep` runs from scratch. The test
tests/diagnose/test_corrupted_recordings.py repeats these diagnoses from the kept runs.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import diagnosis_twins as tw  # noqa: E402

VARIANTS = {
    "clean": ["--camera", "ideal", "--load-noise", "0.005"],
    "corrupted": ["--camera", "lab", "--load-noise", "0.01", "--displacement-offset", "1e-4"],
}


def remeasure(case: str, variant: str, out: Path, log) -> Path:
    mech, strength, seed = tw.CASES[case]
    work = out / "truth" / f"{case}_work"
    if not work.is_dir():
        raise SystemExit(f"{work}: no twin runs for {case}; run benchmarks/diagnosis_twins.py --cases {case} first")
    folder = out / "corrupted" / case / variant
    if not (folder / "truth.json").is_file():
        argv = ["twin", "--config", str(tw.CONFIG), "--profile", tw.PROFILE, "--mechanism", mech, "--seed", str(seed),
                "--levels", str(tw.LEVELS), "--out", str(folder / "recordings"), "--truth", str(folder / "truth.json"),
                "--work", str(work), "--jobs", "1", *VARIANTS[variant]]
        if mech != "none":
            argv += ["--strength", str(strength)]
        tw._timed(argv, log)
    return folder


def diagnose(folder: Path, out: Path, jobs: int, seeds: int, log, extra: tuple = ()) -> dict:
    """demcal diagnose on FOLDER/recordings (EXTRA: more options, e.g. the test's --cached-only)."""
    diag = folder / "diagnosis"
    if not (diag / "diagnosis.json").is_file():
        wall, cpu = tw._timed(["diagnose", "--recordings", str(folder / "recordings"), "--out", str(diag),
                               "--config", str(tw.CONFIG), "--profile", tw.PROFILE, "--levels", str(tw.LEVELS),
                               "--seeds", str(seeds), "--cache", str(out / "cache"), "--jobs", str(jobs), *extra], log)
        (folder / "times.json").write_text(json.dumps({"diagnosis_wall_s": wall, "diagnosis_cpu_s": cpu}))
    return json.loads((diag / "diagnosis.json").read_text())


def answer(d: dict) -> dict:
    named = d.get("mechanism")
    cand = next((c for c in d.get("candidates", []) if c.get("name") == named), None) if named else None
    interval = ((cand or {}).get("parameters") or {}).get("strength", {}).get("interval_95")
    return {"verdict": d.get("verdict"), "named": named,
            # with the statistic: one segment can be located by two (its level and its runs test)
            "located": sorted(f"{r['test']}: {r['segment']} ({r.get('test_kind', '?')})" for r in d.get("located", [])),
            "interval": interval,
            "flagged": (d.get("fit_before") or {}).get("flagged"),
            "flagged_after": (d.get("fit_after") or {}).get("flagged")}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=["hold_relaxation-0.8", "capillary_bridges-0.8"],
                    choices=sorted(tw.CASES))
    ap.add_argument("--out", default=str(tw.ROOT / "results" / "benchmarks" / "diagnosis_twins"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--keep", default=str(tw.KEPT), help="kept folder to start from and add to (the twins benchmark's)")
    ap.add_argument("--no-keep", action="store_true")
    a = ap.parse_args(argv)
    out = Path(a.out)
    kept = None if a.no_keep else Path(a.keep)

    def log(msg):
        sys.stderr.write(f"corrupted_recordings: {msg}\n")
        sys.stderr.flush()

    if kept is not None:
        tw.restore(kept, out, log)
    lines = ["| case | recordings | verdict | named | located | strength interval | flagged misfit before -> after |",
             "|---|---|---|---|---|---|---|"]
    same = []
    for case in a.cases:
        answers = {}
        bench = out / "cases" / case / "diagnosis" / "diagnosis.json"
        if bench.is_file():
            answers["lab camera, 0.5 % (the benchmark's)"] = answer(json.loads(bench.read_text()))
        for variant in VARIANTS:
            folder = remeasure(case, variant, out, log)
            answers[variant] = answer(diagnose(folder, out, a.jobs, a.seeds, log))
            if kept is not None:
                dst = kept / "corrupted" / case / variant
                # a kept diagnosis made again with the same words and numbers (warm, from the cache)
                # keeps its first time: the warm seconds would overwrite what the diagnosis cost
                unchanged = (dst / "diagnosis" / "summary.txt").is_file() and \
                    (dst / "diagnosis" / "summary.txt").read_text() == (folder / "diagnosis" / "summary.txt").read_text()
                (dst / "diagnosis").mkdir(parents=True, exist_ok=True)
                shutil.copyfile(folder / "recordings" / "recordings.yaml", dst / "recordings.yaml")
                for name in tw.DIAGNOSIS_FILES:
                    if (folder / "diagnosis" / name).is_file():
                        shutil.copyfile(folder / "diagnosis" / name, dst / "diagnosis" / name)
                if (folder / "times.json").is_file() and not (unchanged and (dst / "times.json").is_file()):
                    shutil.copyfile(folder / "times.json", dst / "times.json")
                from demcal.diagnose.run_archive import pack
                pack(out / "cache", kept / tw.ARCHIVE, note="benchmarks/diagnosis_twins.py + corrupted_recordings.py")
        for name, ans in answers.items():
            iv = ans["interval"]
            lines.append(f"| {case} | {name} | {ans['verdict']} | {ans['named']} | {'; '.join(ans['located']) or '-'} | "
                         + (f"[{iv[0]:.3g}, {iv[1]:.3g}]" if iv and None not in iv else "-") + " | "
                         + (f"{ans['flagged']:.4g} -> {ans['flagged_after']:.4g}" if ans["flagged_after"] is not None
                            else f"{ans['flagged']}") + " |")
        c, k = answers["clean"], answers["corrupted"]
        same.append(f"{case}: " + ("same answer" if (c["verdict"], c["named"]) == (k["verdict"], k["named"])
                                   else f"DIFFERENT answer ({c['verdict']}/{c['named']} vs {k['verdict']}/{k['named']})")
                    + ("; same located segments" if c["located"] == k["located"] else
                       f"; located segments differ ({c['located']} vs {k['located']})"))
    text = "\n".join(lines) + "\n\n" + "\n".join(f"- {s}" for s in same) + "\n"
    (out / "corrupted").mkdir(parents=True, exist_ok=True)
    (out / "corrupted" / "table.md").write_text(text)
    if kept is not None:
        (kept / "corrupted").mkdir(parents=True, exist_ok=True)
        (kept / "corrupted" / "table.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
