"""The JKR formulas and the measured error of our constant-pull-off approximation (no YADE)."""
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "yade_scripts"))
from demcal_yade import jkr  # noqa: E402


@pytest.mark.parametrize("gamma,r_eff,e_eff", [(0.4, 1.25e-3, 1.65e5), (1.5, 2.5e-3, 3e7)])
def test_jkr_curve_minimum_is_the_pull_off_force(gamma, r_eff, e_eff):
    f_min = min(f for _, f in jkr.curve(gamma, r_eff, e_eff, n=20000))
    assert -f_min == pytest.approx(1.5 * math.pi * gamma * r_eff, rel=1e-4)


def test_jkr_zero_load_overlap_is_where_the_force_vanishes():
    g, r, e = 0.5, 1e-3, 1e6
    a0 = (9 * math.pi * g * r ** 2 / (2 * e)) ** (1 / 3)
    f, d = jkr.force_at_contact_radius(a0, g, r, e)
    assert abs(f) < 1e-12 * jkr.pull_off_force(g, r)
    assert d == pytest.approx(jkr.equilibrium_overlap(g, r, e))


@pytest.mark.parametrize("gamma,r_eff,e_eff", [(0.1, 1e-3, 1e5), (2.0, 3e-3, 1e8)])
def test_approximation_error_is_the_documented_one(gamma, r_eff, e_eff):
    """docs/physics.md states: pull-off exact, zero-load overlap +19 %, separation work -40 % (the JKR
    neck is missing). The errors do not depend on gamma, R* or E* (JKR is self-similar)."""
    err = jkr.approximation_errors(gamma, r_eff, e_eff)
    assert err["pull_off_model_N"] == pytest.approx(err["pull_off_jkr_N"], rel=1e-4)
    assert err["zero_load_overlap_error"] == pytest.approx(0.19, abs=0.01)
    assert err["separation_work_error"] == pytest.approx(-0.40, abs=0.01)
