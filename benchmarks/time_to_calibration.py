"""Time to calibration (issue 17): the same study, target and tolerance calibrated by each method,
over several independent repeats (seed bases moved per repeat), each a whole Snakemake run in its
own folder; prints per method the DEM runs and CPU seconds to the refine stage's verdict and the
verified error. Printing, never asserting.

    .venv/bin/python benchmarks/time_to_calibration.py [--config config/tiny.yaml] [--repeats 3]
        [--methods pb_bbd bbd_replicates sequential sequential_expensive multifidelity] [--jobs 2]
        [--expensive-lift-factor 30] [--out DIR] [--table-only]
        [--parallel N] [--snakemake-args "--workflow-profile profiles/slurm"]

Methods (calibration.method and what it changes in the config):
  pb_bbd                the paper's path: PB screen -> Box-Behnken -> optimum -> verification -> refine
  bbd_replicates        the same with response_surface.replicates: 2 (two seeds per design point)
  sequential            calibration.method: sequential (GP emulator, rounds of --jobs runs) -> refine
  sequential_expensive  sequential at the expensive fidelity: the study's profile with its lift
                        speed factor set to --expensive-lift-factor (profile '<profile>_lift<F>')
  multifidelity         the same expensive profile, with calibration.fidelities.cheap = the study's
                        own profile (co-kriging; the refine stage verifies at the expensive one)
The last two are the pair whose CPU ratio the issue asks for (multi- vs single-fidelity at the
expensive fidelity); the first three run at the study's profile.

Repeat r (0, 1, ...) adds 10000 r to every seed base (screening, response surface, verification,
refine, search) and r to the search's Sobol seed, so the repeats share no run. A finished repeat
(its calibration.json) is read, not rerun; an unfinished one resumes (`--rerun-incomplete`).
CPU seconds are the YADE processes' own (result.json simulation.cpu_time_s) of the repose runs the
calibration used (every stage before the verdict; the bending verification after it is not counted).
Writes DIR/table.csv and DIR/table.md.

On a cluster (docs/slurm.md): `--snakemake-args "--workflow-profile profiles/slurm"` hands every
repeat's simulations to SLURM (the profile's `jobs` then bounds each repeat's jobs; `--jobs` still
sets the search's batch, so the configs and kept rows are the same as on 2 cores) and `--parallel N`
runs N repeats' Snakemake processes at once (each in its own folder, so they share nothing).

Sessions start on a bare machine and a repeat costs ~1 h on 2 cores, so every finished repeat is
kept in the repository (--keep, default KEPT below, one folder per base config): its row
(row.json, with the merged study config's hash and the code commit), study.yaml, and the small
records of how it got there (calibration.json, the search's and the refine stage's decisions and
run tables). A kept repeat whose study config hashes the same is not run again; its row is read.
`--no-keep` neither reads nor writes the kept folder.
"""
from __future__ import annotations

import argparse
import json
import shlex
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
KEPT = ROOT / "docs" / "measurements" / "time-to-calibration"
# a finished repeat's small records, relative to its workdir (what a reader needs to follow it)
KEPT_FILES = ("study.yaml", "results/calibrated/calibration.json", "results/calibrated/rounds.csv",
              "results/sequential/runs.csv", "results/sequential/summary.json", "results/refine/line.json")
KEPT_DIRS = ("results/sequential/decisions", "results/refine/decisions")
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
METHODS = ("pb_bbd", "bbd_replicates", "sequential", "sequential_expensive", "multifidelity")
SEQUENTIAL_METHODS = ("sequential", "sequential_expensive", "multifidelity")
# the repose-run folders a calibration's cost is read from (results/benchmarks/<stage>/...)
CAL_STAGES = ("pb", "bbd", "verify", "refine", "sequential")
# a stage's runs are under results/<stage>/ (pb/runs, bbd/runs, verify/runs, refine/points/*/runs,
# sequential/runs and sequential/cheap); a method's workdir holds only the stages it ran


def expensive_profile(b: dict, lift_factor: float) -> tuple[str, dict]:
    """(name, settings) of the expensive fidelity: the study's profile at another lift speed factor
    (the ladders' knob: docs/measurements/2026-12-13-convergence-tiny.md)."""
    name = f"{b['profile']}_lift{lift_factor:g}"
    return name, {**b["profiles"][b["profile"]], "lift_speed_factor": lift_factor}


def repeat_config(base: Path, method: str, r: int, jobs: int, lift_factor: float = 30.0) -> dict:
    """The study config of one (method, repeat): the base study, the method, its seed bases and
    seed lists moved by 10000 r (the base config's own values, so repeat 0 is the base study)."""
    from demcal.config import load_config
    b = load_config(base)
    cfg = {"extends": str(base.relative_to(ROOT)) if base.is_relative_to(ROOT) else str(base)}
    if method in ("sequential_expensive", "multifidelity"):
        name, settings = expensive_profile(b, lift_factor)
        cfg["profile"], cfg["profiles"] = name, {name: settings}
        # its runs take longer than the study profile's: the job limit scales with the lift time
        runtime = b.get("job_runtime_min", {}).get(b["profile"], 60)
        cfg["job_runtime_min"] = {name: int(runtime * max(1.0, b["profiles"][b["profile"]].get("lift_speed_factor", 1.0) / lift_factor))}
    shift = 10000 * r
    cfg["screening"] = {"seed_base": int(b["screening"]["seed_base"]) + shift}
    cfg["response_surface"] = {"seed_base": int(b["response_surface"]["seed_base"]) + shift}
    cfg["verification"] = {"seeds": [int(x) + shift for x in b["verification"]["seeds"]], "bending": {"enabled": False}}
    seq = b["calibration"]["sequential"]
    cal = {"refine": True, "seed_base": int(b["calibration"]["seed_base"]) + shift,
           "method": "sequential" if method in SEQUENTIAL_METHODS else "pb_bbd"}
    if cal["method"] == "sequential":
        # batch = --jobs; the Sobol seed moves by 1000 r: round k uses seed + k, so r alone would
        # make repeat 2's start repeat 0's round-2 candidate set
        cal["sequential"] = {"seed_base": int(seq["seed_base"]) + shift, "seed": int(seq["seed"]) + 1000 * r,
                             "batch": jobs}
    if method == "bbd_replicates":
        cfg["response_surface"]["replicates"] = 2
    if method == "multifidelity":
        cal["fidelities"] = {"cheap": b["profile"]}
    cfg["calibration"] = cal
    return cfg


def run_seconds(workdir: Path) -> tuple[float, float, int]:
    """(CPU s, wall s, runs without a CPU record) of the repose runs the calibration used. CPU is
    each YADE process' own (result.json simulation.cpu_time_s, from os.wait4); Snakemake's
    benchmark cpu_time samples every 30 s and misses up to that much per run. A run older than
    that record counts its wall time as CPU."""
    cpu = wall = 0.0
    missing = 0
    for stage in CAL_STAGES:
        for res in (workdir / "results" / stage).rglob("result.json"):
            r = json.loads(res.read_text())
            if "simulation" not in r:
                continue  # a stage summary, not a run
            w = float(r.get("wall_time_s") or 0.0)
            c = r["simulation"].get("cpu_time_s")
            missing += c is None
            cpu, wall = cpu + (w if c is None else float(c)), wall + w
    return cpu, wall, missing


def snakemake_command(wd: Path, cfgfile: Path, jobs: int, extra: list[str] | None = None) -> list[str]:
    """One repeat's Snakemake call: local `-j jobs`, or `extra` (e.g. a SLURM workflow profile) in its place."""
    return [str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(wd), "--configfile", str(cfgfile),
            *(extra if extra else [f"-j{jobs}"]), "--rerun-incomplete", "results/calibrated/calibration.json"]


def run_repeat(base: Path, method: str, r: int, out: Path, jobs: int, log, lift_factor: float = 30.0,
               extra: list[str] | None = None) -> dict | None:
    wd = out / f"{method}-{r}"
    wd.mkdir(parents=True, exist_ok=True)
    cal = wd / "results" / "calibrated" / "calibration.json"
    if not cal.is_file():
        cfgfile = wd / "study.yaml"
        cfgfile.write_text(yaml.safe_dump(repeat_config(base, method, r, jobs, lift_factor), sort_keys=False))
        cmd = snakemake_command(wd, cfgfile, jobs, extra)
        log(" ".join(cmd))
        res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        (wd / "snakemake.log").write_text(res.stdout + res.stderr)
        if res.returncode != 0:
            log(f"{method}-{r}: snakemake failed (exit {res.returncode}); see {wd / 'snakemake.log'}")
            return None
    return row(method, r, wd)


def row(method: str, r: int, wd: Path) -> dict | None:
    path = wd / "results" / "calibrated" / "calibration.json"
    if not path.is_file():
        return None
    c = json.loads(path.read_text())
    last = c.get("verified") or c.get("last_round") or {}
    return {"method": method, "repeat": r, "status": c["status"], "dem_runs": c.get("dem_runs"),
            "refine_runs": c.get("refine_runs"),
            # of dem_runs, those at the cheap fidelity (multifidelity only)
            # (a run folder's yade/result.json is YADE's raw output beside the run's own: not a run)
            "cheap_runs": sum(1 for f in (wd / "results" / "sequential" / "cheap").rglob("result.json")
                              if f.parent.name != "yade"), **dict(zip(("cpu_s", "wall_s", "runs_without_cpu"),
                                                            map(lambda v: round(v), run_seconds(wd)))),
            "mean_deg": last.get("mean_deg"), "ci95_deg": last.get("ci95_deg"),
            "error_percent": last.get("relative_error_percent"),
            "profile": c.get("profile")}


def config_hash(cfg: dict) -> str:
    """Hash of the merged study config a repeat runs (base config, method and seed shifts)."""
    import hashlib
    import tempfile

    from demcal.config import load_config
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:  # extends: from the repo root
        yaml.safe_dump(cfg, f, sort_keys=False)
    try:
        merged = load_config(Path(f.name))
    finally:
        Path(f.name).unlink()
    return hashlib.sha256(json.dumps(merged, sort_keys=True, default=str).encode()).hexdigest()[:16]


def kept_row(kept: Path, method: str, r: int, chash: str) -> dict | None:
    path = kept / f"{method}-{r}" / "row.json"
    if not path.is_file():
        return None
    got = json.loads(path.read_text())
    return got["row"] if got.get("config_hash") == chash else None


def keep_repeat(kept: Path, wd: Path, got: dict, chash: str, commit: str) -> None:
    dst = kept / wd.name
    dst.mkdir(parents=True, exist_ok=True)
    for rel in KEPT_FILES:
        if (wd / rel).is_file():
            (dst / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(wd / rel, dst / rel)
    for rel in KEPT_DIRS:
        if (wd / rel).is_dir():
            shutil.copytree(wd / rel, dst / rel, dirs_exist_ok=True)
    (dst / "row.json").write_text(json.dumps({"row": got, "config_hash": chash, "code_commit": commit}, indent=1))


def table(rows: list[dict], out: Path) -> str:
    import pandas as pd
    df = pd.DataFrame(rows)
    df.to_csv(out / "table.csv", index=False)
    lines = [df.to_markdown(index=False, floatfmt=".4g"), ""]
    for m, g in df.groupby("method", sort=False):
        ok = g[g["status"] == "calibrated"]
        lines.append(f"- {m}: {len(ok)} of {len(g)} calibrated; DEM runs median {g['dem_runs'].median():.0f} "
                     f"(range {g['dem_runs'].min()}-{g['dem_runs'].max()}), CPU s median {g['cpu_s'].median():.0f} "
                     f"(range {g['cpu_s'].min()}-{g['cpu_s'].max()})")
    lines += ["", "Against the issue's targets (medians over every repeat run, calibrated or not: a repeat that "
              "ended not calibrated counts what it spent, less than reaching the verdict would have cost):", ""]
    lines += [f"- {t}" for t in target_lines(df)]
    text = "\n".join(lines) + "\n"
    (out / "table.md").write_text(text)
    return text


# the targets (issue 17, "Must show"): sequential in at most 25 DEM runs (median) and at most
# half the CPU s of the paper's path; two fidelities in at most 40 % of the CPU s of the single-
# fidelity search at the expensive fidelity
RUNS_TARGET = 25
CPU_SHARE_VS_PAPER = 0.5
CPU_SHARE_MULTIFIDELITY = 0.4


def target_lines(df) -> list[str]:
    """Each target the rows can judge: met or missed, and by how much."""
    import pandas as pd
    cols = [c for c in ("dem_runs", "cpu_s") if c in df]
    # medians of the rows that have the number (a repeat without a CPU record is left out of that median)
    med = {m: g[cols].apply(lambda c: pd.to_numeric(c, errors="coerce")).median().reindex(["dem_runs", "cpu_s"])
           for m, g in df.groupby("method")}
    n = df.groupby("method").size().to_dict()
    ok = df[df["status"] == "calibrated"].groupby("method").size().to_dict()

    def of(m):  # a repeat that ended not calibrated spent its runs without reaching the verdict asked for
        short = n[m] - ok.get(m, 0)
        return f"{m}, {n[m]} repeat(s)" + (f", {short} not calibrated" if short else "")

    out = []
    def known(*ms):  # every number there, and CPU s to divide by (a repeat without runs has 0)
        return all(m in med and med[m].notna().all() and med[m]["cpu_s"] > 0 for m in ms)

    if known("sequential"):
        runs = med["sequential"]["dem_runs"]
        out.append(f"sequential in <= {RUNS_TARGET} DEM runs: median {runs:.0f} ({of('sequential')}): "
                   + ("met" if runs <= RUNS_TARGET else f"missed by {runs - RUNS_TARGET:.0f} runs ({runs / RUNS_TARGET:.2f} x)"))
        if known("pb_bbd"):
            share = med["sequential"]["cpu_s"] / med["pb_bbd"]["cpu_s"]
            out.append(f"sequential in <= {CPU_SHARE_VS_PAPER:.0%} of pb_bbd's CPU s: {share:.2f} of it "
                       f"({med['sequential']['cpu_s']:.0f} / {med['pb_bbd']['cpu_s']:.0f} s; {of('sequential')}, {of('pb_bbd')}): "
                       + ("met" if share <= CPU_SHARE_VS_PAPER else f"missed by {share / CPU_SHARE_VS_PAPER:.2f} x"))
    if known("multifidelity", "sequential_expensive"):
        share = med["multifidelity"]["cpu_s"] / med["sequential_expensive"]["cpu_s"]
        out.append(f"multifidelity in <= {CPU_SHARE_MULTIFIDELITY:.0%} of sequential_expensive's CPU s: {share:.2f} of it "
                   f"({med['multifidelity']['cpu_s']:.0f} / {med['sequential_expensive']['cpu_s']:.0f} s; "
                   f"{of('multifidelity')}, {of('sequential_expensive')}): "
                   + ("met" if share <= CPU_SHARE_MULTIFIDELITY else f"missed by {share / CPU_SHARE_MULTIFIDELITY:.2f} x"))
    return out or ["(no pair of methods here that a target compares)"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config" / "tiny.yaml"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--methods", nargs="+", choices=METHODS, default=list(METHODS))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--expensive-lift-factor", type=float, default=30.0,
                    help="lift speed factor of the expensive fidelity (sequential_expensive, multifidelity)")
    ap.add_argument("--out", default=str(ROOT / "results" / "benchmarks" / "time_to_calibration"))
    ap.add_argument("--table-only", action="store_true", help="the table of the finished repeats, no simulation")
    ap.add_argument("--keep", default=None, help=f"kept folder of finished repeats (default {KEPT.relative_to(ROOT)}/CONFIG)")
    ap.add_argument("--no-keep", action="store_true", help="neither read nor write kept repeats")
    ap.add_argument("--parallel", type=int, default=1,
                    help="repeats run at once (default 1; more only where their runs go to a cluster)")
    ap.add_argument("--snakemake-args", default="",
                    help="arguments for every repeat's Snakemake in place of -j JOBS, e.g. "
                         "'--workflow-profile profiles/slurm'")
    a = ap.parse_args(argv)
    if a.parallel < 1:
        ap.error(f"--parallel must be at least 1, got {a.parallel}")
    extra = shlex.split(a.snakemake_args)
    out, base = Path(a.out), Path(a.config).resolve()
    out.mkdir(parents=True, exist_ok=True)
    kept = None if a.no_keep else (Path(a.keep) if a.keep else KEPT / base.stem)

    def log(msg):
        sys.stderr.write(f"time_to_calibration: {msg}\n")
        sys.stderr.flush()

    # the code a repeat runs: HEAD when this benchmark starts (recorded with each kept row)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()

    def one(m: str, r: int) -> dict | None:
        wd = out / f"{m}-{r}"
        chash = config_hash(repeat_config(base, m, r, a.jobs, a.expensive_lift_factor))
        # a kept row stays as kept (its code commit is the one it was run at)
        got = None if kept is None else kept_row(kept, m, r, chash)
        if got:
            log(f"{m}-{r}: kept in {kept}")
        elif a.table_only:
            got = row(m, r, wd)
        else:
            got = run_repeat(base, m, r, out, a.jobs, log, a.expensive_lift_factor, extra)
            if got and kept is not None:
                keep_repeat(kept, wd, got, chash, commit)
        if got:
            log(f"{m}-{r}: {got['status']}, {got['dem_runs']} runs, {got['cpu_s']} CPU s")
        return got

    todo = [(m, r) for m in a.methods for r in range(a.repeats)]
    # threads only wait on Snakemake processes; the table keeps the methods' and repeats' order
    with ThreadPoolExecutor(max_workers=a.parallel) as pool:
        rows = [got for got in pool.map(lambda mr: one(*mr), todo) if got]
    if not rows:
        print("no finished repeat")
        return 0
    print(table(rows, out))
    if kept is not None:  # every kept repeat, not only this call's methods
        table([json.loads(f.read_text())["row"] for f in sorted(kept.glob("*/row.json"))], kept)
    return 0


if __name__ == "__main__":
    sys.exit(main())
