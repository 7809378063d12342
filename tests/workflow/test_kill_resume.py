"""Kill the workflow (SIGKILL, like a crash) during the PB fan-out, rerun it, and check that only
the missing runs execute and that the results equal those of an uninterrupted run.

Uses the first four PB runs of config/tiny.yaml as targets so it stays a few minutes long.
"""
from __future__ import annotations

import base64
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from demcal.paths import ROOT  # noqa: E402

from .processes import kill_tree
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
CONFIG = ROOT / "config" / "tiny.yaml"
RUNS = ["01", "02", "03", "04"]

pytestmark = [pytest.mark.yade, pytest.mark.slow]


def cmd(workdir, *args):
    targets = [f"results/pb/runs/{r}/result.json" for r in RUNS]
    return [str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
            "--configfile", str(CONFIG), *args, *targets]


def done(workdir):
    """Runs Snakemake has finished: result.json written and no output of the job still marked
    incomplete. A job killed after it wrote result.json but before Snakemake closed it (pile.png,
    benchmark) is incomplete and rightly rerun; counting it as done made this test flaky on a
    loaded machine, where that window is wide."""
    inc = workdir / ".snakemake" / "incomplete"
    open_paths = {base64.urlsafe_b64decode(m.name).decode() for m in inc.iterdir()} if inc.is_dir() else set()
    return sorted(r for r in RUNS
                  if (workdir / "results" / "pb" / "runs" / r / "result.json").is_file()
                  and not any(p.startswith(f"results/pb/runs/{r}/") for p in open_paths))


def angles(workdir):
    return {r: json.loads((workdir / "results/pb/runs" / r / "result.json").read_text())["angle_deg"]
            for r in done(workdir)}


def test_kill_during_fan_out_then_resume(tmp_path):
    killed, ref = tmp_path / "killed", tmp_path / "reference"
    killed.mkdir()
    ref.mkdir()
    proc = subprocess.Popen(cmd(killed, "-j2"), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    t0 = time.time()
    while len(done(killed)) < 1 and time.time() - t0 < 900:
        time.sleep(1)
    kill_tree(proc)
    before = done(killed)
    assert 1 <= len(before) < len(RUNS), before
    mtimes = {r: (killed / "results/pb/runs" / r / "result.json").stat().st_mtime for r in before}

    subprocess.run(cmd(killed, "--unlock"), check=True, capture_output=True)
    # --keep-going: a parameter set the physics cannot run fails alone (exit 3), and must fail
    # the same way in the reference run below
    res = subprocess.run(cmd(killed, "-j2", "--keep-going", "--rerun-incomplete"), capture_output=True, text=True)
    ran = sorted(set(re.findall(r"wildcards: run=(\d+)", res.stdout + res.stderr)))
    assert ran == sorted(set(RUNS) - set(before)), (ran, before)
    for r in before:  # finished runs were not touched
        assert (killed / "results/pb/runs" / r / "result.json").stat().st_mtime == mtimes[r]

    subprocess.run(cmd(ref, "-j2", "--keep-going"), capture_output=True, text=True)
    assert done(ref), "no PB run of the reference finished"
    assert angles(killed) == angles(ref)  # same config + seed => same runs finish, same numbers
