"""The target-reach check asked of the screening runs before the Box-Behnken design is spent
(demcal.calibrate.reach): a reachable target passes, an unreachable one stops with a message that
names the range, the box and the profile settings that limit it."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from demcal.calibrate.reach import screen_reach
from demcal.config import load_config
from demcal.design.run_table import stage_tables
from demcal.paths import CONFIG_DIR

RESPONSE = "repose_angle_deg"


def sand_screen(angle_of):
    """The dry-sand example's PB-8 design with responses from `angle_of(coded row)` (+ small noise)."""
    cfg = load_config(CONFIG_DIR / "examples" / "dry_sand.yaml")
    names = cfg["screening"]["factors"]
    factors, design = stage_tables(cfg, "pb", names)
    rng = np.random.default_rng(3)
    y = [angle_of(row) + rng.normal(0, 0.3) for _, row in design[names].iterrows()]
    runs = design[["run"] + names].assign(**{RESPONSE: y})
    return cfg, runs, factors


def flat_sand(row):  # the collapsed layers a new user measured: 2-9 deg, friction and rolling matter
    return 5.5 + 1.5 * row["X2"] + 1.2 * row["X3"]


def test_a_target_far_above_the_screen_stops_with_the_reason():
    cfg, runs, factors = sand_screen(flat_sand)
    r = screen_reach(cfg, runs, factors, cfg["response_surface"]["factors"], 33.0, RESPONSE, "tiny")
    assert r["checked"] and not r["reachable"]
    assert r["reach_deg"][1] < 33.0 and r["model_deg"][1] == pytest.approx(5.5 + 1.5 + 1.2, abs=1.0)
    msg = r["reason"]
    for words in ("target 33 deg lies above", "X2, X3, X5", "profile 'tiny'", "lift_speed_factor 10 ",
                  "geometry_scale 0.75", "response_surface.ranges", "screening.check_target: false"):
        assert words in msg, words


def test_a_target_inside_passes_and_below_is_caught_too():
    cfg, runs, factors = sand_screen(flat_sand)
    assert screen_reach(cfg, runs, factors, ["X2", "X3", "X5"], 6.0, RESPONSE, "tiny")["reachable"]
    cfg, steep, factors = sand_screen(lambda row: 25 + 1.5 * row["X2"] + 1.2 * row["X3"])
    low = screen_reach(cfg, steep, factors, ["X2", "X3", "X5"], 5.0, RESPONSE, "tiny")
    assert not low["reachable"] and "lies below" in low["reason"] and "at least" in low["reason"]


def test_the_box_not_the_screen_range_decides():
    """A response-surface box narrower than the screen's range, on the low side of a strong factor:
    the model over that box, not the screen's full range, bounds what the design can reach."""
    cfg, runs, factors = sand_screen(lambda row: 30 + 10 * row["X2"])
    cfg["response_surface"]["ranges"] = {"X2": {"low": 0.3, "high": 0.45}}  # coded -1 .. -0.5 of 0.3-0.9
    r = screen_reach(cfg, runs, factors, ["X2", "X3", "X5"], 35.0, RESPONSE, "tiny")
    assert r["model_deg"][1] == pytest.approx(30 - 5, abs=0.6)
    assert r["reachable"]  # 35 is still inside the observed runs (20-40 deg): no false stop
    far = screen_reach(cfg, runs, factors, ["X2", "X3", "X5"], 45.0, RESPONSE, "tiny")
    assert not far["reachable"]


def test_an_unscreened_box_is_not_judged():
    cfg, runs, factors = sand_screen(flat_sand)
    cfg["factors"]["X7"] = {"parameter": "static_friction", "pair": "sand-steel", "low": 0.1, "high": 0.3}
    r = screen_reach(cfg, runs, factors, ["X7"], 33.0, RESPONSE, "tiny")
    assert r["checked"] is False and r["reachable"] is None and "not" in r["reason"]


def test_the_paper_screen_reaches_its_target():
    from demcal.paths import PAPER_DIR as PAPER  # the paper's own Table 2 runs: 37.36 deg is inside
    from demcal.stats import tables
    f = tables.read_factors(PAPER / "table1_pb_factors.csv", kind="pb")
    runs = tables.read_runs(PAPER / "table2_pb_runs.csv", f)
    cfg = load_config(CONFIG_DIR / "config.yaml")
    r = screen_reach(cfg, runs, f, cfg["response_surface"]["factors"], 37.36, RESPONSE, "tiny")
    assert r["checked"] and r["reachable"]


def test_the_first_sand_screen_stops():
    """The 8 screening runs YADE gave for the sand example as first shipped (lift 100x the lab's
    speed; run 2026-12-15 by tests/workflow/test_unreachable_target.py, kept in tests/calibrate/data):
    0.6-11.5 deg, one residual df. Lenth's sigma, not the one-df residual, bounds the reach."""
    from tests.workflow.test_unreachable_target import first_sand_config
    data = Path(__file__).parent / "data"
    runs = pd.read_csv(data / "first_sand_pb_runs.csv")
    factors = pd.read_csv(data / "first_sand_pb_factors.csv", keep_default_na=False)
    r = screen_reach(first_sand_config(), runs, factors, ["X2", "X3", "X5"], 33.0, RESPONSE, "tiny")
    assert r["sigma_from"] == "lenth" and not r["reachable"] and r["reach_deg"][1] < 30
    assert "lift_speed_factor 100" in r["reason"]
