"""A newcomer follows the README literally: on a fresh clone, the set-up, then a dry run of the
default study and of every study command the README lists, and its one-run command for real, so
the README cannot drift from the code.

The clone is of the committed HEAD (what a newcomer gets); slow: `make setup` builds a new venv.
"""
from __future__ import annotations

import re
import shlex
import subprocess

import pytest

from demcal.paths import ROOT

pytestmark = [pytest.mark.slow, pytest.mark.yade]


def readme_commands() -> list[str]:
    """The lines of the sh block under README's `## Commands`, comments stripped."""
    text = (ROOT / "README.md").read_text()
    m = re.search(r"^## Commands\n.*?```sh\n(.*?)```", text, re.S | re.M)
    assert m, "README.md has no ```sh block under '## Commands'"
    return [c for c in (line.split("#")[0].strip() for line in m.group(1).splitlines()) if c]


def sh(cmd, cwd, timeout=1200):
    return subprocess.run(cmd, cwd=cwd, shell=True, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def clone(tmp_path_factory):
    d = tmp_path_factory.mktemp("newcomer") / "demcal"
    res = subprocess.run(["git", "clone", "-q", str(ROOT), str(d)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    setup = sh("make setup", d)
    assert setup.returncode == 0, setup.stdout[-3000:] + setup.stderr[-3000:]
    return d


def test_readme_names_the_two_commands_first():
    cmds = readme_commands()
    assert cmds[:2] == ["make reproduce", "make test"], cmds
    assert all(c.split()[0] in ("make", "snakemake", "demcal") for c in cmds), cmds


def test_make_targets_run_what_ci_runs(clone):
    """`make test` is what .ci/run runs; `make reproduce` sets up, runs the study, writes the report."""
    assert "make test" in (clone / ".ci" / "run").read_text()
    test = sh("make -n test", clone)
    assert test.returncode == 0 and "pytest" in test.stdout, test.stdout + test.stderr
    rep = sh("make -n reproduce", clone)
    assert rep.returncode == 0, rep.stderr
    study = [line for line in rep.stdout.splitlines() if "snakemake" in line and "--report" not in line]
    assert study, rep.stdout
    for line in study:  # the default study's own command, dry
        res = sh(f"{line} -n", clone, timeout=600)
        assert res.returncode == 0 and "Job stats" in res.stdout, res.stdout[-3000:] + res.stderr[-3000:]
        assert "pb_run" in res.stdout and "bbd_run" in res.stdout


@pytest.mark.parametrize("cmd", [c for c in readme_commands() if c.startswith("snakemake") and "--report" not in c])
def test_readme_study_commands_dry_run(clone, cmd):
    res = sh(f".venv/bin/{cmd} -n", clone, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "Job stats" in res.stdout


def test_readme_one_run_command_runs(clone):
    (cmd,) = [c for c in readme_commands() if c.startswith("demcal repose ")]
    res = sh(f".venv/bin/{cmd}", clone, timeout=900)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    out = clone / shlex.split(cmd)[shlex.split(cmd).index("--out") + 1]
    assert (out / "result.json").is_file() and (out / "pile.png").is_file()
    assert "angle" in res.stdout


@pytest.mark.parametrize("sub", ["locate", "diagnose"])
def test_readme_recordings_commands_parse_and_name_shipped_recordings(sub):
    """The README's `demcal locate` and `demcal diagnose` lines need a finished study (its
    levels.json), so they are not run here: their options must parse and the recordings folder
    they name must ship."""
    import argparse
    import importlib

    from demcal.cli import SUBCOMMANDS

    (cmd,) = [c for c in readme_commands() if c.startswith(f"demcal {sub} ")]
    words = shlex.split(cmd)
    parser = argparse.ArgumentParser(prog=f"demcal {sub}", exit_on_error=False)
    importlib.import_module(SUBCOMMANDS[sub][0]).add_arguments(parser)
    args = parser.parse_args(words[2:])
    assert (ROOT / args.recordings / "recordings.yaml").is_file()

