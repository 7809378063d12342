"""The simulation seen through the recordings' logger: simulated curves resampled at the sampling
steps of the recorded curves before the two are compared.

Why: a testing machine logs a curve at a fixed rate, a simulation writes it far more densely.
Statistics read off the samples (the largest force, the ram position where the force first falls
to nothing) are biased by the sampling itself: a 10 Hz logger misses the press's last instant and
places the unloading's zero-force point only to within one sample. Compared as they are, the
recorded peak force came out ~0.5 N (~2 %) under the simulated one in every twin of the benchmark,
the three null twins included, and the recorded springback 8-13 x the simulated one (one logger
step, 0.17 mm, against a springback of 0.02 mm the logger cannot resolve): differences of the
instrument, not of the material (docs/diagnosis.md, "The simulation seen through the recordings'
logger"). Observing the simulation with the same sampling removes them; the load-cell noise needs
no copy, it is in the recorded replicates' spread.

The steps are read from the recorded curves themselves, in units that do not depend on whose clock
`time_s` runs on (a lab recording's or a simulation's, whose press and hold are faster):
- press and unload (the ram driven at constant speed): ram travel per sample, converted to the
  simulated phase's time by its own ram speed;
- hold (the ram still): the number of samples over the hold, spread over the simulated hold;
- bending (the pin driven at constant speed): pin travel per sample.
Each phase is sampled from its first point, as the twin's logger does (`demcal.diagnose.instruments`),
in either direction: where the simulation is the coarser, its points are joined by straight lines,
as the comparison on a common grid does anyway.
"""
from __future__ import annotations

import numpy as np

from demcal.recordings.curves import BendingCurve, CompressionCurve

PHASES = ("press", "hold", "unload")


def _median_step(values: list[np.ndarray]) -> float:
    diffs = [np.abs(np.diff(v)) for v in values if v.size >= 3]
    diffs = [d[d > 0] for d in diffs]
    diffs = [d for d in diffs if d.size]
    return float(np.median(np.concatenate(diffs))) if diffs else 0.0


def compression_steps(recorded: list[CompressionCurve]) -> dict[str, tuple[str, float]]:
    """Per phase the recordings' logger step: ('travel', metres of ram travel per sample) for
    press and unload, ('samples', samples over the phase) for the hold."""
    out: dict[str, tuple[str, float]] = {}
    for name in PHASES:
        parts = [(np.asarray(c.displacement_m, float)[np.asarray(c.phase) == name],
                  np.asarray(c.time_s, float)[np.asarray(c.phase) == name]) for c in recorded]
        parts = [(d, t) for d, t in parts if d.size >= 3]
        if not parts:
            continue
        if name == "hold":
            out[name] = ("samples", float(np.median([t.size for _, t in parts])))
        else:
            step = _median_step([d for d, _ in parts])
            if step > 0:
                out[name] = ("travel", step)
    return out


def _times(t: np.ndarray, d: np.ndarray, how: tuple[str, float]) -> np.ndarray | None:
    """The logger's sampling instants over one simulated phase, or None to keep its points."""
    kind, value = how
    duration = float(t[-1] - t[0])
    if duration <= 0:
        return None
    if kind == "samples":
        n = int(round(value))
        step = duration / max(n - 1, 1)
    else:
        # the ram's speed in this phase on the simulated clock: over the points where it moves (a
        # simulation may write several points at one ram position, and the ram may stop at the end)
        dd, dt = np.abs(np.diff(d)), np.diff(t)
        moving = (dd > 0) & (dt > 0)
        if not moving.any():
            return None
        step = value / float(np.median(dd[moving] / dt[moving]))
    n = int(np.floor(duration / step + 1e-9)) + 1
    return t[0] + step * np.arange(max(n, 1))


def as_logged_compression(curve: CompressionCurve, steps: dict[str, tuple[str, float]]) -> CompressionCurve:
    """One simulated compression curve as the recordings' logger would have logged it."""
    ph = np.asarray(curve.phase)
    t_all, d_all, f_all = (np.asarray(a, float) for a in (curve.time_s, curve.displacement_m, curve.force_N))
    ts, ds, fs, ps = [], [], [], []
    for name in PHASES:
        sel = ph == name
        if not sel.any():
            continue
        t, d, f = t_all[sel], d_all[sel], f_all[sel]
        when = _times(t, d, steps[name]) if name in steps and t.size >= 2 else None
        if when is not None:
            d, f, t = np.interp(when, t, d), np.interp(when, t, f), when
        ts.append(t), ds.append(d), fs.append(f), ps.append(np.full(t.size, name, dtype=object))
    return CompressionCurve(curve.file, np.concatenate(ts), np.concatenate(ds), np.concatenate(fs),
                            np.concatenate(ps), curve.phase_source)


def bending_step(recorded: list[BendingCurve]) -> float:
    """The recordings' pin travel per sample (0: none to read)."""
    return _median_step([np.asarray(c.displacement_m, float) for c in recorded])


def as_logged_bending(curve: BendingCurve, step_m: float) -> BendingCurve:
    """One simulated bending curve sampled every step_m of pin travel from its first point."""
    d, s = np.asarray(curve.displacement_m, float), np.asarray(curve.stress_Pa, float)
    d = np.maximum.accumulate(d)
    keep = np.r_[True, np.diff(d) > 0]  # np.interp needs increasing abscissae
    d, s = d[keep], s[keep]
    if step_m <= 0 or d.size < 2:
        return curve
    n = int(np.floor((d[-1] - d[0]) / step_m + 1e-9)) + 1
    grid = d[0] + step_m * np.arange(max(n, 1))
    return BendingCurve(getattr(curve, "file", ""), grid, np.interp(grid, d, s))


def compression_as_logged(simulated: list[CompressionCurve], recorded: list[CompressionCurve]) -> list[CompressionCurve]:
    steps = compression_steps(recorded)
    return [as_logged_compression(c, steps) for c in simulated]


def bending_as_logged(simulated: list[BendingCurve], recorded: list[BendingCurve]) -> list[BendingCurve]:
    step = bending_step(recorded)
    return [as_logged_bending(c, step) for c in simulated]
