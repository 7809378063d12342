"""A changed factor range must rewrite the stage's design table: its runs already follow the
config (their --set levels are a rule parameter), and a stale design.csv then disagreed with
them (seen 2026-12-13: bbd_collect stopped with "run 01: simulated X9=0.1, the design says 0.5")."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd
import yaml

from demcal.paths import ROOT  # noqa: E402
SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def make_design(workdir, cfgfile):
    res = subprocess.run([str(SNAKEMAKE), "-j1", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
                          "--configfile", str(cfgfile), "--", "results/bbd/design.csv", "results/pb/design.csv"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout + res.stderr


def test_changed_range_rewrites_the_design(tmp_path):
    cfg = yaml.safe_load((ROOT / "config" / "tiny.yaml").read_text())
    cfg["extends"] = str(ROOT / "config" / "config.yaml")
    cfgfile = tmp_path / "study.yaml"
    cfgfile.write_text(yaml.safe_dump(cfg))
    make_design(tmp_path, cfgfile)
    bbd = pd.read_csv(tmp_path / "results/bbd/design.csv")
    assert sorted(bbd["X9_actual"].round(12).unique()) == [0.4, 0.55, 0.7]

    cfg["response_surface"]["ranges"]["X9"] = {"low": 0.45, "high": 0.65}
    cfgfile.write_text(yaml.safe_dump(cfg))
    log = make_design(tmp_path, cfgfile)
    assert "bbd_setup" in log and "pb_setup" not in log  # only the stage whose tables changed
    bbd = pd.read_csv(tmp_path / "results/bbd/design.csv")
    assert sorted(bbd["X9_actual"].round(12).unique()) == [0.45, 0.55, 0.65]
