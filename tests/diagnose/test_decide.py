"""The decision rule (demcal.diagnose.decide) on synthetic residuals with a known truth: 16
segments, 3 baseline parameters, six candidate signatures. Pure noise and pure parameter errors
must not name a mechanism; a hidden mechanism must be named; an effect outside the library must be
called unexplained; two indistinguishable candidates a tie, with the segment that separates them."""
from __future__ import annotations

import numpy as np
import pytest

from demcal.diagnose.decide import NAMED, NO_MISMATCH, PARAMETER_ERROR, TIE, UNEXPLAINED, decide
from demcal.errors import UserError

N, P = 16, 3
NAMES = [f"seg{i}" for i in range(N)]
LOWER, UPPER = [-2.0] * P, [2.0] * P
MECHS = ["capillary_bridges", "consolidation_adhesion", "compaction_bonds", "hold_relaxation",
         "particle_shape", "agglomerates"]


def library(rng):
    """Baseline sensitivities and six signatures, each acting on its own few segments (as the
    measured signatures do: a mechanism moves some segments, not all), in units of the noise."""
    se = rng.uniform(0.5, 2.0, N)
    J = rng.normal(0.0, 1.0, (N, P)) * se[:, None]
    sigs = {}
    for k, m in enumerate(MECHS):
        s = np.zeros(N)
        idx = rng.choice(N, 4, replace=False)
        s[idx] = rng.choice([-1, 1], 4) * rng.uniform(4.0, 8.0, 4)
        sigs[m] = s * se
    return se, J, sigs


def run(r, se, J, sigs, held=None):
    with np.errstate(divide="ignore", invalid="ignore"):
        flagged = np.abs(r / se) > 2.5
    return decide(r, se, NAMES, baseline_sensitivity=J, baseline_lower=LOWER, baseline_upper=UPPER,
                  signatures=sigs, flagged=flagged, held_out=held)


def held_mask():
    m = np.zeros(N, bool)
    m[12:] = True  # the last 4 segments stand for one held-out test
    return m


def test_pure_noise_claims_nothing_beyond_its_level():
    claims = 0
    for draw in range(200):
        rng = np.random.default_rng(100 + draw)
        se, J, sigs = library(rng)
        d = run(rng.normal(0.0, se), se, J, sigs, held_mask())
        claims += d.mechanism is not None
        assert d.verdict in (NO_MISMATCH, PARAMETER_ERROR, UNEXPLAINED)
    assert claims <= 15, claims  # nominal 5 % of 200 is 10


def test_a_parameter_error_is_not_called_missing_physics():
    named = 0
    for draw in range(100):
        rng = np.random.default_rng(500 + draw)
        se, J, sigs = library(rng)
        r = J @ rng.uniform(-1.5, 1.5, P) + rng.normal(0.0, se)
        d = run(r, se, J, sigs, held_mask())
        named += d.verdict == NAMED
    assert named <= 5, named


@pytest.mark.parametrize("hidden", MECHS)
def test_a_hidden_mechanism_is_named(hidden):
    hits = 0
    for draw in range(50):
        rng = np.random.default_rng(900 + draw)
        se, J, sigs = library(rng)
        r = J @ rng.uniform(-0.5, 0.5, P) + 0.7 * sigs[hidden] + rng.normal(0.0, se)
        d = run(r, se, J, sigs, held_mask())
        hits += d.verdict == NAMED and d.mechanism == hidden
    assert hits >= 45, hits


def test_an_effect_outside_the_library_is_unexplained():
    rng = np.random.default_rng(3)
    se, J, sigs = library(rng)
    alien = np.zeros(N)
    alien[[0, 5, 9, 14]] = [7.0, -6.0, 8.0, -7.0]
    # make it orthogonal (in noise units) to the baseline and to every signature
    basis = np.column_stack([J / se[:, None]] + [s / se for s in sigs.values()])
    q, _ = np.linalg.qr(basis)
    a = alien - q @ (q.T @ alien)
    r = a / np.linalg.norm(a) * 12.0 * se + rng.normal(0.0, se) * 0.3
    d = run(r, se, J, sigs)
    assert d.verdict == UNEXPLAINED and d.mechanism == "unexplained", d.summary
    assert "no mechanism in the library" in d.summary


def test_two_indistinguishable_candidates_are_a_tie_with_the_separating_segment():
    rng = np.random.default_rng(8)
    se, J, sigs = library(rng)
    twin = sigs["capillary_bridges"].copy()
    twin[7] += 3.0 * se[7]  # differs from capillary bridges in one segment only
    sigs["consolidation_adhesion"] = twin
    r = 0.8 * 0.5 * (sigs["capillary_bridges"] + twin) + rng.normal(0.0, se) * 0.2
    d = run(r, se, J, sigs)
    assert d.verdict == TIE and d.mechanism is None, d.summary
    assert d.separating_segment == "seg7"


def test_bad_input_names_what_is_wrong():
    rng = np.random.default_rng(1)
    se, J, sigs = library(rng)
    with pytest.raises(UserError, match="standard error"):
        run(np.zeros(N), np.zeros(N), J, sigs)
    with pytest.raises(UserError, match="signature of agglomerates"):
        run(np.zeros(N), se, J, {**sigs, "agglomerates": np.zeros(3)})


def test_held_out_test_profiles_out_a_parameter_only_it_constrains():
    """Seen on a YADE twin (2026-12-16): hold relaxation flagged in the compression test, the
    bending test held out, and the bonds' force_factor acting on the bending peak only. The twin
    had concealed the mechanism's peak drop with force_factor; refitted without the bending test,
    force_factor is unconstrained, and taken at its calibrated value the mechanism 'predicted' the
    concealed peak badly. Profiled out on the held-out test, the prediction is the mechanism's."""
    se = np.ones(8)
    mech = np.array([40.0, 0, 0, 0, -5.0, 0, 0, 0])  # hold decay up; bending peak down
    J = np.zeros((8, 1))
    J[4, 0] = 5.0  # force_factor: the bending peak only
    r = mech * 1.0 + J[:, 0] * 1.0 + np.array([0.3, -0.2, 0.1, 0.4, -0.1, 0.2, -0.3, 0.1])  # peak concealed
    held = np.array([False] * 4 + [True] * 4)
    flagged = np.array([True] + [False] * 7)
    d = decide(r, se, [f"s{i}" for i in range(8)], baseline_sensitivity=J, baseline_lower=[-0.75],
               baseline_upper=[3.0], signatures={"hold_relaxation": mech}, flagged=flagged, held_out=held)
    assert d.verdict == NAMED and d.mechanism == "hold_relaxation", d.summary
