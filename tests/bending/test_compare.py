"""R2 and peak error of bending curves on synthetic curves with known answers."""
import numpy as np
import pytest

from demcal.bending.compare import (common_grid, compare_curves, compare_files, compare_peak,
                                    peak_error, r2_on_grid)


def test_identical_curves_give_r2_one_and_zero_peak_error():
    d = np.linspace(0, 5e-3, 51)
    s = 5e4 * np.sin(np.pi * d / 5e-3)
    c = compare_curves(d, s, d, s)
    assert c.r2 == pytest.approx(1.0, abs=1e-12)
    assert c.peak_error == pytest.approx(0.0, abs=1e-12)


def test_constant_offset_has_known_r2():
    # measured y = x on [0, 1]; simulated y = x + c. SS_res = n c^2, SS_tot = n var(x):
    # on a uniform grid of n points var(x) = (n+1) / (12 (n-1)), so R2 = 1 - c^2 / var(x)
    n = 101
    x = np.linspace(0, 1, n)
    c = 0.1
    r2, grid = r2_on_grid(x, x + c, x, x, n=n)
    var = (n + 1) / (12 * (n - 1))
    assert r2 == pytest.approx(1 - c * c / var, rel=1e-9)
    assert len(grid) == n


def test_scaled_curve_r2_and_peak_error():
    # sim = 1.1 x meas: peak error exactly +10 %; R2 = 1 - 0.01 sum(m^2) / sum((m - mean)^2)
    x = np.linspace(0, 1, 201)
    m = np.sin(np.pi * x)
    c = compare_curves(x, 1.1 * m, x, m, n=201)
    assert c.peak_error == pytest.approx(0.10, rel=1e-9)
    expect = 1 - 0.01 * np.sum(m ** 2) / np.sum((m - m.mean()) ** 2)
    assert c.r2 == pytest.approx(expect, rel=1e-9)


def test_different_grids_interpolate_onto_the_overlap():
    # a linear measured curve sampled coarsely and a fine simulated one of the same line:
    # linear interpolation is exact, so R2 = 1; the grid spans only the common range
    dm = np.linspace(0, 4e-3, 5)
    ds = np.linspace(1e-3, 6e-3, 300)
    c = compare_curves(ds, 2e7 * ds, dm, 2e7 * dm, n=100)
    assert c.r2 == pytest.approx(1.0, abs=1e-12)
    assert c.grid_min_m == pytest.approx(1e-3)
    assert c.grid_max_m == pytest.approx(4e-3)


def test_unsorted_and_repeated_displacements_are_handled():
    x = np.array([0.0, 2.0, 1.0, 1.0, 3.0])
    y = np.array([0.0, 2.0, 0.5, 1.5, 3.0])   # mean at x=1 is 1.0: the line y = x
    r2, _ = r2_on_grid(x, y, np.array([0, 3.0]), np.array([0, 3.0]), n=31)
    assert r2 == pytest.approx(1.0, abs=1e-12)


def test_a_bad_prediction_gives_negative_r2():
    x = np.linspace(0, 1, 50)
    r2, _ = r2_on_grid(x, 1 - x, x, x)
    assert r2 < 0


def test_peak_only_comparison_paper_numbers():
    # the paper: simulated 50,300 Pa vs measured 51,009 Pa -> -1.39 %
    c = compare_peak(50300.0, 51009.0)
    assert c.r2 is None
    assert c.peak_error == pytest.approx((50300 - 51009) / 51009)
    assert round(c.peak_error * 100, 2) == -1.39


def test_errors():
    with pytest.raises(ValueError):
        common_grid(np.array([0, 1.0]), np.array([2.0, 3.0]))
    with pytest.raises(ValueError):
        peak_error(1.0, 0.0)
    x = np.linspace(0, 1, 10)
    with pytest.raises(ValueError):
        r2_on_grid(x, x, x, np.ones_like(x))


def test_compare_files(tmp_path):
    x = np.linspace(0, 1e-3, 20)
    for name, k in (("sim.csv", 1.0), ("meas.csv", 2.0)):
        (tmp_path / name).write_text("displacement_m,stress_Pa,force_N\n"
                                     + "".join(f"{a},{k * a * 1e7},0\n" for a in x))
    c = compare_files(tmp_path / "sim.csv", tmp_path / "meas.csv")
    assert c.peak_error == pytest.approx(-0.5)
