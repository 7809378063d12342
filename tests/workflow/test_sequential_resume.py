"""The sequential calibration in the workflow, on real YADE at `tiny` (tests/workflow/
sequential_tiny.yaml: 2 factors, a start of 2 settings x 2 seeds, one round of 2, the hand-over,
a refine round of 2 seeds, the posterior): killed (SIGKILL, like a crash) while its second round
runs, then resumed. The resumed run must not rerun a finished run or re-take a finished decision,
and every decision on disk must be the one `sequential.decide` takes on the runs before it (so the
resumed search is the uninterrupted one: the runs themselves are fixed by their seeds, which
test_kill_resume.py checks). About 10 tiny runs on 2 cores.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
import yaml

from demcal.calibrate.sequential import decide
from demcal.calibrate.sequential_files import bounds_of, history_of, round_run_files, settings_of
from demcal.paths import ROOT

from .processes import kill_tree

SNAKEMAKE = Path(sys.executable).parent / "snakemake"
CONFIG = ROOT / "tests" / "workflow" / "sequential_tiny.yaml"

pytestmark = [pytest.mark.yade, pytest.mark.slow]


def cmd(workdir, *args):
    return [str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
            "--configfile", str(CONFIG), *args]


def test_killed_sequential_calibration_resumes_from_its_last_finished_round(tmp_path):
    wd = tmp_path
    seq = wd / "results" / "sequential"
    log = wd / "first_try.log"  # snakemake's own output: the assertion shows its tail
    with open(log, "w") as fh:
        proc = subprocess.Popen(cmd(wd, "-j2"), stdout=fh, stderr=subprocess.STDOUT, start_new_session=True)
    t0 = time.time()
    # decision 1 exists once round 0's 4 runs are in; round 1's runs start right after it
    while not (seq / "decisions" / "1.json").is_file() and time.time() - t0 < 1500:
        assert proc.poll() is None, "the workflow ended before its second round:\n" + log.read_text()[-5000:]
        time.sleep(1)
    time.sleep(5)
    kill_tree(proc)
    d0 = json.loads((seq / "decisions" / "0.json").read_text())
    d1 = json.loads((seq / "decisions" / "1.json").read_text())
    assert d0["action"] == "simulate" and len(d0["seeds"]) == 4, d0
    assert d1["action"] == "simulate", d1
    round0 = [wd / f for f in round_run_files(d0)]
    assert all(f.is_file() for f in round0)
    assert not (wd / "results" / "calibrated" / "calibration.json").exists()
    finished_before = {(1, sd) for sd in d1["seeds"] if (wd / f"results/sequential/runs/1/{sd}/result.json").is_file()}
    stamps = {f: f.stat().st_mtime for f in round0 + [seq / "decisions" / "0.json", seq / "decisions" / "1.json"]}

    subprocess.run(cmd(wd, "--unlock"), check=True, capture_output=True)
    res = subprocess.run(cmd(wd, "-j2", "--rerun-incomplete"), capture_output=True, text=True, timeout=2400)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out[-5000:]
    ran = {(int(k), int(sd)) for k, sd in re.findall(r"rule seq_run:.*?wildcards: round=(\d+), seed=(\d+)", out, re.S)}
    unfinished = {(1, sd) for sd in d1["seeds"] if (1, sd) not in finished_before}
    assert ran == unfinished, (ran, unfinished)  # round 1's killed runs, and no round-0 run
    for f, t in stamps.items():  # finished runs and decisions untouched
        assert f.stat().st_mtime == t, f

    # every decision is the rule's own on the runs before it: what an uninterrupted search takes
    cfg = yaml.safe_load(next((wd / "results" / "config").glob("study_config-*.yaml")).read_text())
    names, bounds = bounds_of(pd.read_csv(seq / "factors.csv", keep_default_na=False))
    decisions = [json.loads(p.read_text()) for p in sorted((seq / "decisions").glob("*.json"),
                                                            key=lambda p: int(p.stem))]
    assert decisions[-1]["action"] == "handover" and all(d["action"] == "simulate" for d in decisions[:-1])
    s = settings_of(cfg["calibration"]["sequential"])
    for k, d in enumerate(decisions):
        history = history_of(decisions[:k], names, "angle_deg", read=lambda p: json.loads((wd / p).read_text()))
        again = decide(history, k, bounds, cfg["optimisation"]["target_deg"], cfg["calibration"]["tolerance_deg"], s)
        again["factors"] = names
        assert json.loads(json.dumps(again)) == d, k

    # the search handed over to the refine stage, which ended with a verdict; the posterior exists
    line = json.loads((wd / "results" / "refine" / "line.json").read_text())
    assert line["source"] == "sequential" and line["factors"] == ["X9", "X10"]
    cal = json.loads((wd / "results" / "calibrated" / "calibration.json").read_text())
    assert cal["status"] in ("calibrated", "not_calibrated") and cal["reason"], cal
    assert cal["dem_runs"] == 6 + cal["refine_runs"] and cal["refine_runs"] >= 2, cal
    summary = json.loads((seq / "summary.json").read_text())
    assert summary["runs"] == 6 and summary["reason"] in ("max_runs", "threshold"), summary
    post = json.loads((wd / "results" / "calibrated" / "posterior.json").read_text())
    assert set(post["factors"]) == {"X9", "X10"} and post["effective_sample_size"] >= 200, post
    assert (wd / "results" / "calibrated" / "posterior.png").is_file()
    assert (seq / "search.png").is_file()
