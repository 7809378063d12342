"""Springback read off coarsely sampled unloading curves (issue 16's defect of 2026-12-21: every
replicate on the same sample, zero spread, a one-step difference scored as 435,466 standard
errors). Synthetic curves, pure numpy: the false-positive rate of the springback segment stays
within its nominal level with the resolution floor, is far above it without, and a real
difference of a few steps is still found."""
from types import SimpleNamespace

import numpy as np

from demcal.diagnose.compression import SPRINGBACK_FORCE, compression_segments
from demcal.diagnose.noise import standardised_residual

DMAX, F0 = 0.030, 20000.0


def curve(rng, *, springback, step, phase, sd=0.002):
    """Press, 60 s hold, unload sampled every `step` of ram travel from `phase` (the grid's offset,
    one per instrument); the unloading force falls as (remaining travel)^1.5 to zero at DMAX -
    springback (sd: relative scatter of the springback between replicates, far below one step)."""
    sb = springback * rng.normal(1.0, sd)
    d_p = np.linspace(0, DMAX, 200)
    f_p = F0 * (d_p / DMAX) ** 2
    t_p = d_p / 0.0016667
    t_h = t_p[-1] + np.linspace(0.2, 60, 100)
    f_h = np.full(t_h.size, F0 * 0.9)
    d_u = DMAX - phase - step * np.arange(int((1.5 * springback - phase) / step) + 1)
    f_u = f_h[-1] * np.clip((d_u - (DMAX - sb)) / sb, 0, 1) ** 1.5
    t_u = t_h[-1] + (DMAX - d_u) / 0.0016667
    return SimpleNamespace(time_s=np.concatenate([t_p, t_h, t_u]),
                           displacement_m=np.concatenate([d_p, np.full(t_h.size, DMAX), d_u]),
                           force_N=np.concatenate([f_p, f_h, f_u]),
                           phase=np.array(["press"] * 200 + ["hold"] * 100 + ["unload"] * d_u.size, dtype=object))


def springback_segment(rng, *, sim_sb, rec_sb, sim_step, rec_step, m=3, k=3):
    ps, pr = rng.uniform(0, sim_step), rng.uniform(0, rec_step)  # each side's grid, one offset
    sims = [curve(rng, springback=sim_sb, step=sim_step, phase=ps) for _ in range(m)]
    recs = [curve(rng, springback=rec_sb, step=rec_step, phase=pr) for _ in range(k)]
    return next(s for s in compression_segments(sims, recs) if s.name == "springback")


def p_values(rng, draws, *, floor=True, **kw):
    out = []
    for _ in range(draws):
        s = springback_segment(rng, **kw)
        steps = dict(sim_step=s.sim_step, rec_step=s.rec_step) if floor else {}
        out.append(standardised_residual(s.sim, s.rec, **steps).p_value)
    return np.array(out)


def test_crossing_is_interpolated_between_samples():
    rng = np.random.default_rng(0)
    step = 4e-4
    true_free = 0.004 * (1 - SPRINGBACK_FORCE ** (2 / 3))  # where the force is 1 % of its start
    err, nearest = [], []
    for _ in range(60):
        c = curve(rng, springback=0.004, step=step, phase=rng.uniform(0, step), sd=0.0)
        s = next(x for x in compression_segments([c, c], [c]) if x.name == "springback")
        assert abs(s.sim_step - step) < 1e-12
        err.append(abs(s.rec[0] - true_free))
        # the first sample at or below the level, as before the fix: off by up to one step
        ph = np.asarray(c.phase) == "unload"
        d, f = np.asarray(c.displacement_m)[ph], np.asarray(c.force_N)[ph]
        nearest.append(abs(DMAX - d[np.flatnonzero(f <= SPRINGBACK_FORCE * f[0])[0]] - true_free))
    # uniform grid offsets: the first sample below is off by ~step/2 on average, the interpolated
    # crossing by much less (the force is smooth over one step here)
    assert np.mean(nearest) > 0.35 * step, np.mean(nearest) / step
    assert np.mean(err) < 0.2 * step and max(err) < 0.5 * step, (np.mean(err) / step, max(err) / step)


def test_quantised_null_is_flagged_at_its_nominal_rate_only_with_the_floor():
    rng = np.random.default_rng(42)
    kw = dict(sim_sb=0.004, rec_sb=0.004, sim_step=4e-4, rec_step=2.5e-4)
    p = p_values(rng, 400, **kw)
    assert np.mean(p < 0.05) <= 0.08, np.mean(p < 0.05)  # nominal 0.05 (+2.5 binomial sd over 400 draws)
    p_raw = p_values(np.random.default_rng(42), 400, floor=False, **kw)
    assert np.mean(p_raw < 0.05) > 0.3, np.mean(p_raw < 0.05)  # the defect: spread-only noise flags rounding


def test_a_difference_of_two_steps_is_still_found():
    # the floor is conservative (the interpolated crossing is better than a step: 0 of 400 null
    # draws flagged above), but it costs little power: 2 simulated steps apart is found
    rng = np.random.default_rng(7)
    p = p_values(rng, 200, sim_sb=0.004, rec_sb=0.004 + 8e-4, sim_step=4e-4, rec_step=2.5e-4)
    assert np.mean(p < 0.05) >= 0.9, np.mean(p < 0.05)
