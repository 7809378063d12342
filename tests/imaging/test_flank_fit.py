import math

import numpy as np
import pytest

from demcal.errors import UserError
from demcal.measure.flank_fit import fit_flank


def rounded_profile(angle_deg, height=1.0, n=400):
    """Straight flank with a flat toe tail (rolled-out particles) and a rounded crest."""
    tan = math.tan(math.radians(angle_deg))
    s = np.linspace(0, 2 * height / tan, n)
    h = height - s * tan
    crest = h > 0.9 * height
    h[crest] = height - (s[crest] * tan) ** 2 / (0.2 * height) - 0.05 * height  # parabola, C1 at 0.9
    h[crest] = np.minimum(h[crest], height)
    h = np.where(h < 0.08 * height, 0.08 * height * np.exp((h - 0.08 * height) / (0.08 * height)), h)
    return s, h


def test_exact_line_recovered():
    s = np.linspace(0, 10, 50)
    fit = fit_flank(s, 8 - s * math.tan(math.radians(33)), pile_height=8.0)
    assert fit.angle_deg == pytest.approx(33.0, abs=1e-9)
    assert fit.r_squared == pytest.approx(1.0)
    assert fit.rms_residual < 1e-9
    assert fit.h_low == pytest.approx(0.15 * 8) and fit.h_high == pytest.approx(0.85 * 8)


def test_zone_rule_ignores_toe_tail_and_rounded_crest():
    s, h = rounded_profile(36.0)
    fit = fit_flank(s, h, pile_height=float(h.max()))
    assert fit.angle_deg == pytest.approx(36.0, abs=0.3)
    # the same fit over all points is visibly wrong: the zone rule is what makes it right
    everything = fit_flank(s, h, pile_height=float(h.max()), toe_fraction=0.0, crest_fraction=1.0)
    assert abs(everything.angle_deg - 36.0) > 3.0


@pytest.mark.parametrize("toe,crest", [(0.5, 0.5), (-0.1, 0.8), (0.2, 1.2)])
def test_bad_fractions(toe, crest):
    with pytest.raises(UserError, match="toe_fraction"):
        fit_flank(np.arange(5.0), np.arange(5.0), pile_height=4.0, toe_fraction=toe, crest_fraction=crest)


def test_too_few_points_names_flank():
    with pytest.raises(UserError, match="left flank.*need at least 3"):
        fit_flank(np.array([0.0, 1.0]), np.array([1.0, 0.5]), pile_height=1.0, what="left flank")


def test_vertical_and_overhanging_walls_and_rising_lines():
    """The angle runs on past vertical (measured inside the pile from the floor); a line that
    rises outward beyond the overhang tolerance is refused, never reported as an angle."""
    from demcal.measure.flank_fit import MAX_OVERHANG_DEG
    h = np.linspace(0.0, 1.0, 50)
    wall = fit_flank(np.full(h.size, 0.3), h, pile_height=1.0)
    assert wall.angle_deg == pytest.approx(90.0)
    lean = 3.0  # deg past vertical: the wall's top leans out
    over = fit_flank(0.3 + h * math.tan(math.radians(lean)), h, pile_height=1.0)
    assert over.angle_deg == pytest.approx(90.0 + lean)
    s = np.linspace(0.0, 1.0, 50)
    with pytest.raises(UserError, match="rises outward"):
        fit_flank(s, 0.2 + 0.5 * s, pile_height=1.0)
    steep = 90.0 + MAX_OVERHANG_DEG + 2.0
    with pytest.raises(UserError, match="rises outward"):
        fit_flank(0.3 + h * math.tan(math.radians(steep - 90.0)), h, pile_height=1.0)
