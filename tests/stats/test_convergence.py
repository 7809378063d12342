"""The convergence verdicts on synthetic run tables with known answers (no simulation)."""
import numpy as np
import pandas as pd
import pytest

from demcal import convergence as conv
from demcal.errors import UserError

SEEDS = [1, 2, 3, 4]


def runs(shifts, noise, own_noise=None):
    """Base angles 30 + noise_i per seed; variant k adds shifts[k], the same seed noise, and
    (if given) its own per-seed noise own_noise[k]."""
    rows = []
    own_noise = own_noise or {}
    for variant, shift in {"base": 0.0, **shifts}.items():
        extra = own_noise.get(variant, np.zeros(len(SEEDS)))
        for s, e, x in zip(SEEDS, noise, extra):
            rows.append({"profile": "p", "variant": variant, "knob_value": 0.5, "seed": s,
                         "angle_deg": 30.0 + shift + e + x, "n_particles": 100, "wall_time_s": 1.0})
    return pd.DataFrame(rows)


def test_shift_and_se_are_the_paired_textbook_figures():
    noise = np.array([-3.0, 1.0, 3.0, -1.0])        # seed-to-seed spread, shared by the pair
    own = np.array([0.1, -0.2, 0.2, -0.1])          # what the refinement adds per seed
    t = conv.convergence_table(runs({"dt_safety": 0.2}, noise, {"dt_safety": own}), tolerance_deg=1.0)
    row = t[t.variant == "dt_safety"].iloc[0]
    assert row.shift_deg == pytest.approx(0.2)
    assert row.shift_se_deg == pytest.approx(own.std(ddof=1) / 2)      # sd(d)/sqrt(4)
    assert row.shift_ci95_deg == pytest.approx(3.182446 * own.std(ddof=1) / 2, rel=1e-5)  # t(0.975, 3)
    # the shared spread (sd 2.6 deg) cancels in the pairs: 0.2 +- 0.29 lies inside +-1
    assert row.verdict == "converged"


def test_unpaired_spread_would_hide_a_converged_knob_but_pairing_does_not():
    noise = np.array([-3.0, 2.0, 3.0, -2.0])
    t = conv.convergence_table(runs({"a": 0.0}, noise, {"a": np.array([0.05, -0.05, 0.05, -0.05])}),
                               tolerance_deg=1.0)
    assert t[t.variant == "a"].verdict.item() == "converged"


def test_verdicts_converged_not_converged_undetermined():
    quiet = np.array([-0.1, 0.05, 0.1, -0.05])
    t = conv.convergence_table(runs({"a": 0.1, "b": 3.0, "c": -3.0}, quiet), tolerance_deg=1.0)
    v = dict(zip(t.variant, t.verdict))
    assert v == {"base": "", "a": "converged", "b": "not converged", "c": "not converged"}
    # the refinement itself scatters the angle per seed far wider than the tolerance
    t = conv.convergence_table(runs({"a": 0.0}, quiet, {"a": np.array([-3.0, 2.0, 3.0, -2.0])}),
                               tolerance_deg=1.0)
    assert t[t.variant == "a"].verdict.item() == "undetermined"
    assert conv.profile_verdicts(t) == {"p": "undetermined"}
    t = conv.convergence_table(runs({"a": 0.0, "b": 3.0}, quiet), tolerance_deg=1.0)
    assert conv.profile_verdicts(t) == {"p": "not converged"}
    t = conv.convergence_table(runs({"a": 0.0, "b": 0.1}, quiet), tolerance_deg=1.0)
    assert conv.profile_verdicts(t) == {"p": "converged"}


def test_variants_refine_each_knob_and_respect_floors():
    prof = {"particle_scale": 1.0, "dt_safety": 0.3, "stiffness_reduction": 1, "lift_speed_factor": 100}
    v = conv.variants(prof, {"particle_scale": 0.8, "dt_safety": 0.5, "stiffness_reduction": 0.3})
    assert v == {"base": {}, "particle_scale": {"particle_scale": 0.8}, "dt_safety": {"dt_safety": 0.15}}
    with pytest.raises(UserError, match="refine_by.dt_safty"):
        conv.variants(prof, {"dt_safty": 0.5})


def test_mismatched_seeds_are_refused():
    t = runs({"a": 0.0}, np.zeros(4))
    t = t[~((t.variant == "a") & (t.seed == 4))]
    with pytest.raises(UserError, match="same seeds"):
        conv.convergence_table(t, tolerance_deg=1.0)


def test_ladder_rungs_are_named_and_clamped_at_the_floor():
    prof = {"stiffness_reduction": 10.0, "lift_speed_factor": 100.0}
    v = conv.variants(prof, {"stiffness_reduction": [0.3, 0.1, 0.05], "lift_speed_factor": [0.3, 0.1]})
    # 10 x 0.1 = 1 is the floor; 10 x 0.05 would be 0.5, clamped to 1 and so left out (a repeat)
    assert v == {"base": {}, "stiffness_reduction": {"stiffness_reduction": 3.0},
                 "stiffness_reduction_2": {"stiffness_reduction": 1.0},
                 "lift_speed_factor": {"lift_speed_factor": 30.0},
                 "lift_speed_factor_2": {"lift_speed_factor": 10.0}}


@pytest.mark.parametrize("spec, match", [
    ([0.1, 0.3], "coarse to fine"),       # finer first
    ([0.5, 2.0], "same direction"),       # both sides of 1
    ([1.0], "same direction"),            # repeats the base
    ([], "factor > 0"),
    ([0.5, -0.1], "factor > 0"),
])
def test_bad_ladders_are_refused_with_the_field(spec, match):
    with pytest.raises(UserError, match=f"refine_by.dt_safety.*{match}|{match}"):
        conv.variants({"dt_safety": 0.3}, {"dt_safety": spec})


def ladder_runs(level_shifts, noise, knob="lift_speed_factor", base_value=100.0, own=None):
    """Base + rungs of one knob: angle = 30 + level shift + shared seed noise (+ own noise)."""
    rows, own = [], own or {}
    names = ["base"] + [conv.variant_name(knob, i) for i in range(1, len(level_shifts))]
    for i, (name, shift) in enumerate(zip(names, level_shifts)):
        for s, e, x in zip(SEEDS, noise, own.get(i, np.zeros(len(SEEDS)))):
            rows.append({"profile": "p", "variant": name, "knob": "" if i == 0 else knob,
                         "knob_value": np.nan if i == 0 else base_value * 0.3 ** i, "seed": s,
                         "angle_deg": 30.0 + shift + e + x, "n_particles": 100, "wall_time_s": 1.0 + i})
    return pd.DataFrame(rows), {"p": {knob: base_value}}


def test_ladder_finds_the_value_from_which_a_knob_is_converged():
    # the angle moves by 6 deg from the base to rung 1, then by 0.2 deg to rung 2
    runs_, base = ladder_runs([-6.0, 0.0, 0.2], np.array([-3.0, 1.0, 3.0, -1.0]),
                              own={0: np.array([0.1, -0.1, 0.1, -0.1])})
    lad = conv.ladder_table(runs_, base, tolerance_deg=1.0)
    assert list(lad.value) == pytest.approx([100.0, 30.0, 9.0])
    assert list(lad.verdict) == ["not converged", "converged", ""]
    assert lad.shift_vs_finest_deg.iloc[0] == pytest.approx(-6.2)
    assert lad.converged_from.iloc[0] == pytest.approx(30.0)
    md = conv.ladder_markdown(lad, 1.0)
    assert "converged from 30 (within 1 deg of 9)" in md and "(finest)" in md


def test_ladder_with_no_converged_level_says_so():
    runs_, base = ladder_runs([0.0, 4.0, 8.0], np.array([-3.0, 1.0, 3.0, -1.0]))
    lad = conv.ladder_table(runs_, base, tolerance_deg=1.0)
    assert lad.converged_from.isna().all()
    assert "no level shown within 1 deg of 9" in conv.ladder_markdown(lad, 1.0)
    # a one-rung knob is no ladder: the main table covers it
    one, base = ladder_runs([0.0, 4.0], np.zeros(4))
    assert conv.ladder_table(one, base, 1.0).empty


def test_seeds_to_decide_is_the_least_n_whose_interval_clears_the_tolerance():
    from scipy import stats
    n = conv.seeds_to_decide(0.0, 2.0, 1.0)
    half = lambda k: stats.t.ppf(0.975, k - 1) * 2.0 / np.sqrt(k)  # noqa: E731
    assert half(n) < 1.0 <= half(n - 1)
    assert conv.seeds_to_decide(3.0, 2.0, 1.0) < n          # a shift far outside is quicker to show
    assert conv.seeds_to_decide(1.0, 2.0, 1.0) == np.inf     # on the tolerance: never


def test_cost_multiplier_follows_the_refined_knobs():
    """A 30x slower lift costs 30x, a 100x stiffer material 10x (dt ~ k^-0.5), 0.8x particles
    0.8^-4; unknown knobs and the base cost 1; a coarsening costs less than 1."""
    base = {"lift_speed_factor": 30.0, "stiffness_reduction": 100.0, "particle_scale": 1.0, "dt_safety": 0.3}
    assert conv.cost_multiplier(base, {}) == 1.0
    assert conv.cost_multiplier(base, {"lift_speed_factor": 1.0}) == pytest.approx(30.0)
    assert conv.cost_multiplier(base, {"stiffness_reduction": 1.0}) == pytest.approx(10.0)
    assert conv.cost_multiplier(base, {"particle_scale": 0.8}) == pytest.approx(0.8 ** -4)
    assert conv.cost_multiplier(base, {"dt_safety": 0.6}) == pytest.approx(0.5)
    assert conv.cost_multiplier({**base, "rest_max_time": 2.0}, {"rest_max_time": 4.0}) == 1.0
