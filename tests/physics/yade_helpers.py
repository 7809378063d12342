"""Shared helpers for tests that run real YADE (Debian's python3 + libyade)."""
from __future__ import annotations

import copy
import json
import subprocess
from pathlib import Path

import pytest

from demcal.config import load_config
from demcal.sim import yade_runner
from demcal.sim.scaling import resolved_profile, scaled_model


def yade_importable() -> bool:
    try:
        env = yade_runner.yade_env()
    except Exception:
        return False
    proc = subprocess.run([yade_runner.SYSTEM_PYTHON, "-c", "import yade"], env=env,
                          capture_output=True, timeout=60)
    return proc.returncode == 0


requires_yade = pytest.mark.skipif(not yade_importable(), reason="YADE (Debian package yade) not installed")


def probe_params(kind: str, pair: str, **probe) -> dict:
    """The default study's materials, pairs and contact model at full stiffness, plus a probe."""
    cfg = load_config()
    params = scaled_model(cfg, resolved_profile(cfg, "paper"), "paper", seed=0, levels={})
    params["contact_model"]["pair_update_period"] = 1
    params["probe"] = {"kind": kind, "pair": pair, "radius": 2.5e-3, "speed": 0.1,
                       "pull_speed": 2e-5, "press_overlap": 0.005, "dt_safety": 0.2, **probe}
    return params


def distinct_pair_values(params: dict) -> dict:
    """Give every pair its own values so a test can tell which pair a contact took them from."""
    p = copy.deepcopy(params)
    for k, key in enumerate(sorted(p["pairs"])):
        p["pairs"][key] = {"restitution": 0.15 + 0.07 * k, "static_friction": 0.3 + 0.05 * k,
                           "rolling_friction": 0.03 + 0.02 * k, "surface_energy": 0.1 + 0.15 * k}
    return p


def run_probe(params: dict, out: Path) -> dict:
    return yade_runner.run_script("contact_probe.py", params, out, timeout=600)
