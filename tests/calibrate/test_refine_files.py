"""The refine stage's pieces outside YADE: the line from the reduced model, point ids, levels,
and the final answer's table (calibration.json)."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from demcal.calibrate.line import gradient, point_id, point_levels, position_of, refinement_line
from demcal.calibrate.summary import calibration_summary
from demcal.errors import UserError

FACTORS = pd.DataFrame({"factor": ["X6", "X9", "X10"], "parameter": ["rolling_friction", "surface_energy",
                        "surface_energy"], "pair": ["RRS-RRS", "RRS-RRS", "RHB-RRS"], "low": [0.02, 0.1, 0.2],
                        "high": [0.06, 0.7, 0.8], "unit": ["", "J/m2", "J/m2"]})
COEF = {"Intercept": 39.5, "X9": 23.9, "X10": 7.0, "X9X10": -2.0, "X10^2": -4.1}


def poly(x):
    x6, x9, x10 = x
    return 39.5 + 23.9 * x9 + 7.0 * x10 - 2.0 * x9 * x10 - 4.1 * x10 ** 2


def test_gradient_matches_finite_differences():
    at = {"X6": 0.3, "X9": -0.2, "X10": 0.4}
    g = gradient(COEF, ["X6", "X9", "X10"], at)
    x, h = np.array([0.3, -0.2, 0.4]), 1e-6
    fd = [(poly(x + h * e) - poly(x - h * e)) / (2 * h) for e in np.eye(3)]
    assert np.allclose(g, fd, atol=1e-6) and g[0] == 0.0


def test_line_starts_at_the_optimum_and_levels_stay_in_the_box():
    opt = {"coded": {"X6": 0.0, "X9": -0.04, "X10": -0.14}}
    line = refinement_line({"reduced": {"coefficients": COEF}}, opt, FACTORS)
    assert np.isclose(np.linalg.norm(line["direction"]), 1.0) and line["model_slope"] > 20
    at0 = point_levels(line, FACTORS, 0.0)
    assert np.isclose(at0["X9"], 0.4 + (-0.04) * 0.3) and at0["X6"] == 0.04
    far = point_levels(line, FACTORS, 50.0)  # clipped to the box, not beyond
    assert far["X9"] <= 0.7 + 1e-12 and far["X10"] <= 0.8 + 1e-12


def test_flat_model_is_refused():
    with pytest.raises(UserError, match="flat"):
        refinement_line({"reduced": {"coefficients": {"Intercept": 30.0}}},
                        {"coded": {"X6": 0, "X9": 0, "X10": 0}}, FACTORS)


@pytest.mark.parametrize("s", [0.0, 0.408211, -0.25, 1.5])
def test_point_id_round_trips(s):
    pid = point_id(s)
    assert position_of(pid) == pytest.approx(s, abs=1e-6) and "." not in pid and "-" not in pid


def test_summary_of_a_calibrated_refinement():
    rows = [{"round": 0, "position": 0.0, "point": "sp0_000000", "seeds": 4, "angles": [25.0, 27.0, 26.0, 28.0],
             "X6": 0.04, "X9": 0.39, "X10": 0.46},
            {"round": 1, "position": 0.45, "point": "sp0_450000", "seeds": 6,
             "angles": [37.0, 37.5, 36.8, 37.9, 37.2, 37.6], "X6": 0.04, "X9": 0.51, "X10": 0.51}]
    final = {"action": "calibrated", "reason": "inside"}
    s, table = calibration_summary(final, rows, FACTORS, 37.36, 2.0, n_runs=40, run_seconds=1200.0,
                                   profile="tiny", refine_runs=10)
    assert s["status"] == "calibrated" and s["rounds"] == 2 and s["dem_runs"] == 40
    v = s["verified"]
    assert v["n_seeds"] == 6 and v["ci95_deg"][0] < v["mean_deg"] < v["ci95_deg"][1]
    assert abs(v["mean_deg"] - 37.36) + (v["ci95_deg"][1] - v["mean_deg"]) <= 2.0
    assert s["parameters"]["X9"] == {"value": 0.51, "unit": "J/m2", "parameter": "surface_energy", "pair": "RRS-RRS"}
    assert list(table["inside"]) == [False, True]


def test_summary_of_a_pooled_line_calibration_reports_the_line_interval():
    rows = [{"round": 0, "position": 0.0, "point": "sp0_000000", "seeds": 8, "angles": [30.0, 31.0, 29.0, 32.0] * 2,
             "X6": 0.04, "X9": 0.39, "X10": 0.46},
            {"round": 1, "position": 0.45, "point": "sp0_450000", "seeds": 5,
             "angles": [36.0, 39.5, 35.8, 38.9, 37.2], "X6": 0.04, "X9": 0.51, "X10": 0.51}]
    final = {"action": "calibrated", "reason": "the line", "rule": "pooled_line",
             "interval": {"mean_deg": 37.3, "half_width_deg": 1.1, "runs": 13, "settings": 2}}
    s, _ = calibration_summary(final, rows, FACTORS, 37.36, 2.0, n_runs=40, run_seconds=1.0, profile="tiny",
                               refine_runs=13)
    v = s["verified"]
    assert v["ci95_deg"] == [37.3 - 1.1, 37.3 + 1.1] and "13 refine runs at 2 settings" in v["from"]
    assert v["own_seeds"]["n_seeds"] == 5 and v["n_seeds"] == 5  # the final setting's own runs, beside it


def test_summary_reports_every_run_at_the_final_setting_when_they_decided():
    """The pooled rule stays at a close setting and adds runs: the verdict rests on all of them, and
    calibration.json must say so (its interval, its run count), with the last round's own beside it.
    A budget stop's last_round quotes the same interval its reason does."""
    rows = [{"round": k, "position": 0.1, "point": "sp0_100000", "seeds": n, "angles": a, "X6": 0.04, "X9": 0.5,
             "X10": 0.5} for k, (n, a) in enumerate([(6, [30.0, 44.0, 36.0, 41.0, 33.0, 39.0]),
                                                       (4, [38.0, 35.0, 40.0, 34.0])])]
    for action, key in (("calibrated", "verified"), ("not_calibrated", "last_round")):
        final = {"action": action, "reason": "r", "rule": "pooled_line",
                 "interval": {"mean_deg": 37.0, "half_width_deg": 1.9, "runs": 10, "settings": 1}}
        s, _ = calibration_summary(final, rows, FACTORS, 37.36, 2.0, n_runs=30, run_seconds=1.0, profile="tiny",
                                   refine_runs=10)
        v = s[key]
        assert v["n_seeds"] == 10 and v["ci95_deg"] == [37.0 - 1.9, 37.0 + 1.9], v
        assert "all 10 refine runs at the final setting" in v["from"] and v["own_seeds"]["n_seeds"] == 4


@pytest.mark.parametrize("rule", ["one_setting", "pooled_line"])
def test_the_refine_stage_file_loop_with_either_rule(tmp_path, monkeypatch, rule):
    """refine_decide's loop on disk (decisions/<k>.json, runs/<seed>/result.json) with synthetic
    angles: it stops calibrated, every decision is the one the rule takes again on the files before
    it (what a resumed workflow relies on), and the pooled rule's rounds never reuse a seed."""
    import json
    from pathlib import Path
    from demcal.calibrate.line import round_run_files
    from demcal.calibrate.refine_round import next_decision
    monkeypatch.chdir(tmp_path)
    line = {"start": [0.0, 0.0], "direction": [1.0, 0.0], "model_slope": 8.0, "factors": ["X9", "X10"]}
    settings = {"tolerance_deg": 2.0, "max_runs": 300, "first_seeds": 8, "max_seeds": 250, "rule": rule}
    seeds = [5000 + i for i in range(1, 301)]
    rng = np.random.default_rng(4)
    paths, used = [], []
    for k in range(40):
        d = next_decision(line, settings, 37.36, seeds, "angle_deg", paths)
        p = tmp_path / f"decisions/{k}.json"
        p.parent.mkdir(exist_ok=True)
        p.write_text(json.dumps(d))
        if d["action"] != "simulate":
            break
        for f in round_run_files(d, seeds):
            f = tmp_path / f
            if not f.exists():  # a finished run is never made again
                f.parent.mkdir(parents=True, exist_ok=True)
                f.write_text(json.dumps({"angle_deg": 30.0 + 10.0 * d["position"] + rng.normal(0, 4.5)}))
                used.append(f)
        paths.append(p)
    assert d["action"] == "calibrated", d["reason"]
    assert d["rule"] == rule and d["runs_used"] == len(used)
    for k in range(len(paths)):  # resumed: the same decisions from the same files
        again = next_decision(line, settings, 37.36, seeds, "angle_deg", paths[:k])
        assert again == json.loads(paths[k].read_text())
    if rule == "pooled_line":
        runs = [f for q in paths for f in round_run_files(json.loads(q.read_text()), seeds)]
        assert len({Path(f).parent.name for f in runs}) == len(runs)  # no seed twice
        assert d["interval"]["settings"] >= 2
