"""A run that cannot succeed fails loudly, writes no result.json, and opens no network port."""
from __future__ import annotations

import copy
import subprocess
import sys
import time
from pathlib import Path

import pytest

from demcal.config import load_config
from demcal.sim import yade_runner
from demcal.sim.repose_params import repose_params
from yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, requires_yade]
from demcal.paths import ROOT  # noqa: E402


def _demcal(*args, cfg_path=None):
    cmd = [sys.executable, "-m", "demcal.cli", "repose", "--profile", "tiny", "--seed", "1", *args]
    if cfg_path:
        cmd += ["--config", str(cfg_path)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def test_time_step_far_above_critical_fails_with_a_reason(tmp_path):
    """The config schema caps dt_safety at 1; the YADE script itself must still catch a run that
    diverges, so the resolved parameters are given 30 x the P-wave critical step directly."""
    cfg = load_config()
    params = repose_params(cfg, "tiny", 1, {})
    params["numerics"]["dt_safety"] = 30.0
    with pytest.raises(yade_runner.SimulationError, match="diverged|left the domain"):
        yade_runner.run_script("repose.py", params, tmp_path)
    assert not (tmp_path / "result.json").exists()
    assert (tmp_path / "log.txt").exists()


def test_cli_refuses_an_unstable_time_step_before_simulating(tmp_path):
    import yaml
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["profiles"]["tiny"]["dt_safety"] = 30.0
    path = tmp_path / "unstable.yaml"
    path.write_text(yaml.safe_dump(cfg))
    proc = _demcal("--out", str(tmp_path / "run"), cfg_path=path)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "dt_safety" in proc.stderr
    assert not (tmp_path / "run").exists()


def test_never_at_rest_fails_with_a_reason(tmp_path):
    cfg = load_config()
    params = repose_params(cfg, "tiny", 1, {})
    params["numerics"]["settle_max_time"] = 0.01    # far too short to settle a poured column
    with pytest.raises(yade_runner.SimulationError, match="never came to rest"):
        yade_runner.run_script("repose.py", params, tmp_path)
    assert not (tmp_path / "result.json").exists()


def _listening_pids():
    """PIDs that own a listening TCP/UDP socket, from `ss -ltunp`."""
    out = subprocess.run(["ss", "-ltunpH"], capture_output=True, text=True).stdout
    pids = set()
    for line in out.splitlines():
        for part in line.split("pid=")[1:]:
            pids.add(int(part.split(",")[0]))
    return pids, out


def test_a_running_simulation_opens_no_listening_socket(tmp_path):
    if subprocess.run(["which", "ss"], capture_output=True).returncode != 0:
        pytest.fail("`ss` (iproute2) is needed to list sockets")
    cfg = load_config()
    params = repose_params(cfg, "tiny", 1, {})
    out = tmp_path / "run"
    out.mkdir()
    (out / "params.json").write_text(__import__("json").dumps(params))
    proc = subprocess.Popen([yade_runner.SYSTEM_PYTHON, str(yade_runner.YADE_SCRIPTS / "repose.py"),
                             str(out / "params.json"), str(out)], env=yade_runner.yade_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        time.sleep(8)   # well into the simulation: YADE imported, engines running
        assert proc.poll() is None, "simulation ended before the sockets could be listed"
        pids, listing = _listening_pids()
        assert proc.pid not in pids, listing
        # and, for comparison, the launcher this replaces would listen on 9000 and 21000
    finally:
        proc.kill()
        proc.wait()
