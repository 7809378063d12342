"""A snakemake call with another config in the same folder (even a dry run) must not change the
config that the jobs of a running study read: each effective config is its own
content-addressed file. (Seen 2026-12-13: dry runs of tiny.yaml and dry_sand.yaml during a
running convergence study made three of its runs simulate sand.)"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import yaml

from demcal.paths import ROOT  # noqa: E402
SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def dry_run(workdir, configfile):
    res = subprocess.run([str(SNAKEMAKE), "-n", "-p", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
                          "--configfile", str(ROOT / configfile)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout + res.stderr


def test_each_config_gets_its_own_file_and_jobs_name_theirs(tmp_path):
    out_tiny = dry_run(tmp_path, "config/tiny.yaml")
    files = sorted((tmp_path / "results" / "config").glob("study_config-*.yaml"))
    assert len(files) == 1
    tiny_file, tiny_text = files[0], files[0].read_text()
    assert yaml.safe_load(tiny_text)["profile"] == "tiny"
    assert f"--config {tiny_file.relative_to(tmp_path)}" in out_tiny  # the jobs' command lines

    dry_run(tmp_path, "config/examples/dry_sand.yaml")
    files = sorted((tmp_path / "results" / "config").glob("study_config-*.yaml"))
    assert len(files) == 2
    assert tiny_file.read_text() == tiny_text  # untouched by the other config
    sand = next(f for f in files if f != tiny_file)
    assert "sand" in yaml.safe_load(sand.read_text())["materials"]

    dry_run(tmp_path, "config/tiny.yaml")  # the same config again: the same file, no third one
    assert len(list((tmp_path / "results" / "config").glob("study_config-*.yaml"))) == 2
