"""results/bending/summary.json from synthetic seed curves with known statistics (no YADE)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from demcal.bending.summary import NO_CURVE_REASON, mean_curve, summarize


def _run(seed, peak, d_max=2e-3):
    d = np.linspace(0, d_max, 101)
    return {"seed": seed, "bending_strength_Pa": peak, "peak_displacement_m": d_max / 2,
            "curve": (d, peak * np.sin(np.pi * d / d_max))}


def test_mean_sd_and_error_of_the_mean_peak():
    s = summarize([_run(1, 50_000.0), _run(2, 40_000.0)], 51_009.0, 50_300.0, profile="tiny")
    assert s["seeds"] == [1, 2] and s["n_repeats"] == 2
    assert s["mean_strength_Pa"] == 45_000.0
    assert math.isclose(s["sd_strength_Pa"], np.std([50_000.0, 40_000.0], ddof=1))
    assert math.isclose(s["relative_error_percent"], 100 * 6_009 / 51_009)
    assert math.isclose(s["signed_error_percent"], -100 * 6_009 / 51_009)
    assert s["paper_simulated_strength_Pa"] == 50_300.0
    assert s["r2_per_seed"] is None and s["r2_mean_curve"] is None and s["r2_reason"] == NO_CURVE_REASON


def test_one_seed_has_no_sd_and_no_measurement_no_error():
    s = summarize([_run(7, 30_000.0)], None)
    assert s["sd_strength_Pa"] is None and s["relative_error_percent"] is None


def test_r2_per_seed_and_of_the_mean_curve():
    runs = [_run(1, 50_000.0), _run(2, 40_000.0)]
    measured = runs[0]["curve"]  # seed 1 is the "measurement": R2 1 for it, below 1 for the mean
    s = summarize(runs, 50_000.0, measured_curve=measured)
    assert math.isclose(s["r2_per_seed"]["1"], 1.0)
    assert s["r2_per_seed"]["2"] < 1.0
    # mean curve = 0.9 x the measured one: R2 = 1 - 0.01 sum(y^2) / SS_tot (here on the 101 input
    # points; the comparison's 200-point grid moves it in the third digit)
    d, y = measured
    ss_tot = np.sum((y - y.mean()) ** 2)
    assert math.isclose(s["r2_mean_curve"], 1 - 0.01 * np.sum(y ** 2) / ss_tot, abs_tol=3e-3)
    assert s["r2_reason"] is None


def test_no_overlap_gives_a_reason_not_a_crash():
    runs = [_run(1, 50_000.0)]
    far = (np.array([1.0, 2.0]), np.array([0.0, 1.0]))
    s = summarize(runs, 50_000.0, measured_curve=far)
    assert s["r2_per_seed"]["1"] is None and "overlap" in s["r2_reason"]


def test_mean_curve_covers_the_common_range_only():
    x, y = mean_curve([_run(1, 2.0, 2e-3)["curve"], _run(2, 2.0, 1e-3)["curve"]])
    assert x[0] == 0 and math.isclose(x[-1], 1e-3)
    with pytest.raises(ValueError):
        mean_curve([(np.array([0, 1.0]), np.array([0, 1.0])), (np.array([2, 3.0]), np.array([0, 1.0]))])


def test_study_summary_states_the_fit_and_the_paper_value():
    from demcal.report.summary import bending_sentence, why_bending
    s = summarize([_run(1, 50_000.0), _run(2, 40_000.0)], 51_009.0, 50_300.0, profile="tiny")
    line = bending_sentence(s)
    assert "45,000" in line and "51,009" in line and "50,300" in line and "not computed" in line
    assert "by construction" in why_bending(s, "tiny")  # the bond rule was fitted at tiny
    assert "not recalibrated" in why_bending(s, "standard")
    assert "off" in bending_sentence(None)
