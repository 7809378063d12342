"""The hold decay segment: the force lost while the ram is held, from the mean force over the
hold's first and last tenth (compression.HOLD_WINDOW), so that one sample's load-cell noise or the
transient at the ram stop does not pass for relaxation (docs/diagnosis.md, "The hold decay from the
hold's first and last tenth"). No YADE: curves made by hand."""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from demcal.diagnose.compression import HOLD_WINDOW, compression_segments
from demcal.diagnose.locate import locate


def curve(hold_force, press_peak=None):
    n_press, n_unload = 50, 50
    hold_force = np.asarray(hold_force, float)
    peak = hold_force[0] if press_peak is None else press_peak
    press = np.linspace(0.0, peak, n_press)
    unload = np.linspace(hold_force[-1], 0.0, n_unload)
    force = np.concatenate([press, hold_force, unload])
    disp = np.concatenate([np.linspace(0, 1e-3, n_press), np.full(len(hold_force), 1e-3),
                           np.linspace(1e-3, 0.8e-3, n_unload)])
    return SimpleNamespace(time_s=np.arange(len(force)) * 1e-3, displacement_m=disp, force_N=force,
                           phase=["press"] * n_press + ["hold"] * len(hold_force) + ["unload"] * n_unload)


def decay(c):
    segs = {s.name: s for s in compression_segments([c, c], [c])}
    return segs["force decay during the hold"].sim[0]


def test_a_linear_relaxation_is_measured_between_the_tenths_means():
    n, f0, lost = 200, 28.0, 2.0
    c = curve(np.linspace(f0, f0 - lost, n))
    k = int(HOLD_WINDOW * n)
    first, last = f0 - lost * (k - 1) / 2 / (n - 1), f0 - lost + lost * (k - 1) / 2 / (n - 1)
    assert decay(c) == pytest.approx((first - last) / first)


def test_one_low_first_sample_is_not_relaxation():
    """The ram-stop transient: the first hold sample 0.7 N under a flat hold (what agglomerates'
    mats do at tiny) moved the two-sample decay by -0.025; from the tenths it moves by ~1/25 of that."""
    flat = np.full(245, 28.0)
    dipped = flat.copy()
    dipped[0] -= 0.7
    two_sample = (dipped[0] - dipped[-1]) / dipped[0]
    assert two_sample == pytest.approx(-0.0257, abs=1e-3)
    assert abs(decay(curve(dipped))) < abs(two_sample) / 20


def test_load_cell_noise_on_single_samples_does_not_locate_a_flat_hold():
    """Three recorded holds with 1 % sample noise against three noise-free simulated ones, same
    physics: over 100 draws the segment is flagged at about the nominal rate, where the two-sample
    value's spread is set by a handful of samples (here the decay's noise is ~25x smaller)."""
    rng = np.random.default_rng(7)
    n, f0 = 245, 28.0
    flagged = 0
    spreads = []
    for _ in range(100):
        sim = [curve(np.linspace(f0, f0 * (1 - 0.005 + rng.normal(0, 0.0015)), n)) for _ in range(3)]
        rec_forces = [np.linspace(f0, f0 * (1 - 0.005 + rng.normal(0, 0.0015)), n) + rng.normal(0, 0.01 * f0, n)
                      for _ in range(3)]
        rec = [curve(f) for f in rec_forces]
        spreads.append(np.std([decay(c) for c in rec]))
        seg = next(s for s in compression_segments(sim, rec) if s.name == "force decay during the hold")
        rows = [r for r in locate([seg]) if r.get("test_kind") == "standardised residual"]
        flagged += any(r["flagged"] for r in rows)
    print(f"flagged in {flagged} of 100 draws; median recorded spread {np.median(spreads):.4f}")
    assert flagged <= 100 * 0.05 + 3 * np.sqrt(100 * 0.05 * 0.95)  # nominal 5 %, 3 binomial sd of slack
    two_sample_sd = 0.01 * np.sqrt(2)  # two independent samples at 1 % each
    assert np.median(spreads) < two_sample_sd / 3
