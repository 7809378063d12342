"""A study whose box cannot reach its target says so before it spends the design: the dry-sand
example as a new user first ran it (lift 100x the lab's speed, its first box; every pile a
collapsed layer of 2-9 deg against a 33 deg target) stops at `target_reach` after its 8
screening runs, with the reason in the log, and no Box-Behnken run is started.

Real YADE: 8 screening runs of ~30 s on 2 cores."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from demcal.config import load_config
from demcal.paths import CONFIG_DIR, ROOT

SNAKEMAKE = Path(sys.executable).parent / "snakemake"
pytestmark = [pytest.mark.yade, pytest.mark.slow]

# the example as first shipped: its factor ranges, baseline pairs and lift speed
FIRST_SAND_FACTORS = {"X1": (0.3, 0.7), "X2": (0.3, 0.7), "X3": (0.05, 0.25), "X4": (0.3, 0.7), "X5": (0.2, 0.6),
                      "X6": (0.02, 0.18)}
FIRST_SAND_PAIRS = {"sand-sand": {"restitution": 0.5, "static_friction": 0.5, "rolling_friction": 0.15},
                    "sand-steel": {"restitution": 0.5, "static_friction": 0.4, "rolling_friction": 0.10}}


def first_sand_config() -> dict:
    cfg = load_config(CONFIG_DIR / "examples" / "dry_sand.yaml")
    cfg["profiles"]["tiny"]["lift_speed_factor"] = 100
    cfg["profile"] = "tiny"
    for name, (low, high) in FIRST_SAND_FACTORS.items():
        cfg["factors"][name].update(low=low, high=high)
    for pair, values in FIRST_SAND_PAIRS.items():
        cfg["contact"]["pairs"][pair].update(values)
    cfg["response_surface"]["factors"] = ["X2", "X3", "X5"]
    cfg["response_surface"]["ranges"] = {}
    cfg["optimisation"]["target_deg"] = 33.0
    cfg["calibration"] = {"refine": False}
    return cfg


def test_sand_box_that_cannot_reach_33_deg_stops_before_the_design(tmp_path):
    (tmp_path / "sand.yaml").write_text(yaml.safe_dump(first_sand_config(), sort_keys=False))
    res = subprocess.run([str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                          "--configfile", str(tmp_path / "sand.yaml"), "-j2"],
                         capture_output=True, text=True, timeout=1800)
    out = res.stdout + res.stderr
    assert res.returncode != 0, out[-3000:]
    assert "target_reach" in out
    log = (tmp_path / "logs" / "pb" / "target_reach.log").read_text()
    assert "target 33 deg lies above everything the screen reached" in log, log[-3000:]
    assert "lift_speed_factor 100" in log and "screening.check_target: false" in log
    assert len(list((tmp_path / "results" / "pb" / "runs").glob("*/result.json"))) == 8
    assert not (tmp_path / "results" / "pb" / "target_reach.json").exists()  # no output that looks valid
    assert not (tmp_path / "results" / "bbd" / "runs").exists()               # the design was not spent
