"""The simulation seen through the recordings' logger (demcal.diagnose.logger): a dense simulated
curve resampled at the recorded curves' steps is the curve the twin's logger writes from it, on
the simulation's clock or the lab's; and it takes the logger's own bias out of a comparison: a
recording of the very same model no longer reads a lower peak force and a larger springback than
the simulation (docs/diagnosis.md, "The simulation seen through the recordings' logger")."""
import numpy as np
import pytest

from demcal.diagnose import compression as comp
from demcal.diagnose.instruments import log_bending, log_compression
from demcal.diagnose.logger import (as_logged_bending, bending_as_logged, compression_as_logged,
                                    compression_steps)
from demcal.recordings.curves import BendingCurve, CompressionCurve
from tests.diagnose import synthetic as syn

SPEED = 0.16667  # ram speed on the simulation's clock, m/s (tiny's)
HOLD_S = 0.05  # the simulated hold
LOGGER_S = 1e-3  # one logged sample per millisecond of the simulation's press: 0.17 mm of travel
HOLD_CLOCK = 12.5  # lab seconds per simulated second during the hold: a sample every 80 us
SPRINGBACK_M = 2e-5  # far below one logged step of travel


def dense_curve(rng, n=4000, springback_m=SPRINGBACK_M) -> CompressionCurve:
    """A simulated press (force ~ travel^1.5, largest at its last instant), a slightly relaxing hold
    and an unloading whose force is gone after SPRINGBACK_M of retraction, written densely."""
    d_max = 0.0155 * (1 + 0.03 * rng.uniform(-1, 1))  # softer or stiffer mats end at other instants
    f_max = 28.7
    t_p = d_max / SPEED
    t1 = np.linspace(0.0, t_p, n)
    d1 = SPEED * t1
    f1 = f_max * (d1 / d_max) ** 1.5
    t2 = t_p + np.linspace(0.0, HOLD_S, n // 4)[1:]
    f2 = f_max * (1 - 0.005 * (1 - np.exp(-(t2 - t_p) / 0.01)))
    back = 0.0023
    t3 = t2[-1] + np.linspace(0.0, back / SPEED, n // 2)[1:]
    d3 = d_max - SPEED * (t3 - t2[-1])
    f3 = f2[-1] * np.clip(1 - (d_max - d3) / springback_m, 0.0, None)
    phase = np.array(["press"] * t1.size + ["hold"] * t2.size + ["unload"] * t3.size, dtype=object)
    return CompressionCurve("sim", np.r_[t1, t2, t3], np.r_[d1, np.full(t2.size, d_max), d3],
                            np.r_[f1, f2, f3], phase)


def logged(curve, rng, noise_share=0.0) -> CompressionCurve:
    df = log_compression(curve, lab_dt_s=LOGGER_S, press_clock=1.0, hold_clock=HOLD_CLOCK,
                         noise_share=noise_share, rng=rng)
    return CompressionCurve("rec", df.time_s.to_numpy(), df.displacement_m.to_numpy(), df.force_N.to_numpy(),
                            df.phase.to_numpy(dtype=object))


def on_lab_clock(c: CompressionCurve, clocks: dict[str, float]) -> CompressionCurve:
    """The same samples with time_s in lab seconds: each phase's simulated seconds x its clock."""
    t = np.asarray(c.time_s, float)
    out, start = np.empty_like(t), 0.0
    for name in ("press", "hold", "unload"):
        sel = np.flatnonzero(c.phase == name)
        out[sel] = start + (t[sel] - t[sel[0]]) * clocks[name]
        start = out[sel[-1]]
    return CompressionCurve(c.file, out, c.displacement_m, c.force_N, c.phase)


def stats(c):
    return (float(comp._phase(c, "press")[2].max()), comp._springback(c), comp._decay(c))


def test_a_simulated_curve_through_the_logger_is_what_the_twins_logger_writes_on_either_clock():
    sim = dense_curve(np.random.default_rng(1))
    rec = logged(sim, np.random.default_rng(0))
    lab = on_lab_clock(rec, {"press": 100.0, "hold": 1200.0, "unload": 100.0})  # a lab's clock: other seconds
    for recorded in (rec, lab):
        seen = compression_as_logged([sim], [recorded])[0]
        for name in ("press", "hold", "unload"):
            assert (seen.phase == name).sum() == (rec.phase == name).sum(), name
        peak, springback, decay = stats(seen)
        assert (peak, springback) == pytest.approx(stats(rec)[:2], rel=1e-6)
        # the hold is spread by its count of samples, the twin's by its step: they differ by < 1 step
        assert decay == pytest.approx(stats(rec)[2], rel=1e-3)
    steps = compression_steps([lab])
    assert steps["press"] == ("travel", pytest.approx(SPEED * LOGGER_S, rel=1e-6))
    assert steps["hold"][0] == "samples"


def test_the_loggers_bias_leaves_a_comparison_of_the_same_model():
    """20 recordings and 5 simulations of one model: compared as the simulation writes its curves,
    the recorded peak is low (the logger misses the press's last instant) and the springback one
    logged step of travel, 8 x the simulated one; through the logger both agree."""
    sims = [dense_curve(np.random.default_rng(s)) for s in range(1, 6)]
    recs = [logged(dense_curve(np.random.default_rng(100 + s)), np.random.default_rng(s), noise_share=0.005)
            for s in range(20)]
    mean = lambda cs, i: float(np.mean([stats(c)[i] for c in cs]))  # noqa: E731
    native_peak, native_sb = mean(recs, 0) - mean(sims, 0), mean(recs, 1) / mean(sims, 1)
    seen = compression_as_logged(sims, recs)
    seen_peak, seen_sb = mean(recs, 0) - mean(seen, 0), mean(recs, 1) / mean(seen, 1)
    assert native_peak < -0.15 and native_sb > 5.0  # the bias the kept twins showed (docs/diagnosis.md)
    assert abs(seen_peak) < 0.1 and seen_sb == pytest.approx(1.0, abs=0.1)


def test_a_bending_curve_through_the_logger_is_what_the_twins_logger_writes():
    b = syn.bending(np.random.default_rng(2))
    step = 1.6667e-5
    df = log_bending(b, step_m=step, noise_share=0.0, rng=np.random.default_rng(0))
    rec = BendingCurve("rec", df.displacement_m.to_numpy(), df.stress_Pa.to_numpy())
    seen = bending_as_logged([b], [rec])[0]
    assert seen.displacement_m == pytest.approx(rec.displacement_m, rel=1e-9, abs=1e-12)
    assert seen.stress_Pa == pytest.approx(rec.stress_Pa, rel=1e-9)
    assert as_logged_bending(b, 0.0) is b  # nothing to read a step from: the curve as it is


def test_located_segments_compare_the_simulation_as_the_recordings_logger_saw_it():
    """Through the segments the diagnosis tests: with the very same model on both sides, neither
    the peak force nor the springback stands out (compared as written, the springback did by
    construction: one logged step against a fraction of it)."""
    from demcal.diagnose.build import build_segments
    from demcal.diagnose.locate import RESIDUAL, locate
    from demcal.diagnose.simulated import BendingRun
    from demcal.recordings.load import Recordings

    bend = syn.bending(np.random.default_rng(2))
    runs = [BendingRun(f"sim{s}", s, "tiny", float(bend.stress_Pa.max()), dense_curve(np.random.default_rng(s)),
                       BendingCurve("sim", bend.displacement_m, bend.stress_Pa)) for s in range(1, 6)]
    recs = [logged(dense_curve(np.random.default_rng(100 + s)), np.random.default_rng(s), noise_share=0.005)
            for s in range(8)]
    built = build_segments(Recordings("twin", compression_curves=recs), [], runs, as_logged=True)
    rows = {(r["test"], r["segment"]): r for r in locate(built.segments) if r["test_kind"] == RESIDUAL}
    for seg in ("peak force", "springback"):
        assert abs(rows[("compression", seg)]["statistic"]) < 3.0, seg
    # ... and the summary says why the springback's agreement is no evidence: one logged step
    assert any(c.startswith("springback: the recorded mats are free within about one logged step") for c in built.cautions)
    resolved = [logged(dense_curve(np.random.default_rng(100 + s), springback_m=1e-3), np.random.default_rng(s))
                for s in range(3)]  # a mat that springs back 6 steps: resolved, no caution
    assert not any(c.startswith("springback") for c in build_segments(
        Recordings("twin", compression_curves=resolved), [], runs).cautions)
