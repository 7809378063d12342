"""Compression-curve segments: loading slope, peak force, force decay during the hold, unloading
slope, springback. A curve is any object with time_s, displacement_m, force_N and phase
('press'/'hold'/'unload' per point; demcal.recordings.curves.CompressionCurve).

Slopes are least-squares force/displacement (the unloading one relative to the force at its start) over the points between LOW and HIGH of the phase's
largest force (the ends bend: contact seating at the start, the ram turning at the top). The
runs test sees each phase's force on a common grid over the range every curve covers.
"""
from __future__ import annotations

import numpy as np

from demcal.diagnose.segments import Segment, check_replicates, on_grid, slope

LOW, HIGH = 0.1, 0.9
# the hold's force at its start and end: the mean over this share of its samples. One sample each
# measured the load cell's noise and the ~1-sample transient at the ram stop more than the force
# lost while the ram is held (docs/diagnosis.md, "The hold decay from the hold's first and last tenth")
HOLD_WINDOW = 0.1
SPRINGBACK_FORCE = 0.01  # the mat is free once the force is under 1 % of the force at unloading


def _phase(c, name):
    sel = np.asarray(c.phase) == name
    return np.asarray(c.time_s, float)[sel], np.asarray(c.displacement_m, float)[sel], np.asarray(c.force_N, float)[sel]


def _loading(c):
    _, d, f = _phase(c, "press")
    band = (f >= LOW * f.max()) & (f <= HIGH * f.max())
    return slope(d[band], f[band])


def _unloading(c):
    # relative to the force at the start of unloading, so that force lost during the hold does not
    # show a second time as a softer unloading: positive, the fraction of it lost per metre
    _, d, f = _phase(c, "unload")
    band = (f >= LOW * f[0]) & (f <= HIGH * f[0])
    # d falls and f falls as the ram retracts: df/dd > 0 is already the positive fraction per metre
    return slope(d[band], f[band] / f[0])


def _hold_ends(f) -> tuple[float, float]:
    """(mean force over the hold's first HOLD_WINDOW of samples, over its last), at least one sample each."""
    k = max(1, int(HOLD_WINDOW * len(f)))
    return float(np.mean(f[:k])), float(np.mean(f[-k:]))


def _decay(c):
    _, _, f = _phase(c, "hold")
    first, last = _hold_ends(f)
    return (first - last) / first


def _free_point(c) -> tuple[float, float]:
    """(ram position where the unloading force first falls to SPRINGBACK_FORCE of its start, the
    sampling step there). The position is interpolated linearly between the two samples around
    the crossing; the step is the displacement between them, the resolution of the position (a
    curve sampled every step cannot place the crossing better than within it)."""
    _, d, f = _phase(c, "unload")
    level = SPRINGBACK_FORCE * f[0]
    free = np.flatnonzero(f <= level)
    if not free.size:  # never free within the record: its last sample
        return float(d[-1]), float(abs(d[-1] - d[-2])) if d.size >= 2 else 0.0
    i = int(free[0])
    if i == 0:
        return float(d[0]), 0.0
    f0, f1, d0, d1 = f[i - 1], f[i], d[i - 1], d[i]
    x = d1 if f0 == f1 else d0 + (level - f0) * (d1 - d0) / (f1 - f0)
    return float(x), float(abs(d1 - d0))


def _springback(c):
    _, d_hold, _ = _phase(c, "hold")
    return float(d_hold[-1] - _free_point(c)[0])


def _springback_step(c):
    return _free_point(c)[1]


def springback_unresolved(curves) -> float | None:
    """The logged step of ram travel (m, the largest of the curves') where the curves' median
    springback is within about one step (1.5): a springback that short is under the logger's
    resolution (single curves read later only where the load cell's noise kept the force above
    the free level), so the segment's agreement says nothing about the material. None where it
    is resolved, or a curve has no hold and unloading."""
    if not curves or any((np.asarray(c.phase) == name).sum() < 2 for c in curves for name in ("hold", "unload")):
        return None
    step = max(_springback_step(c) for c in curves)
    return step if step > 0 and np.median([_springback(c) for c in curves]) <= 1.5 * step else None


def _common(xs):
    return max(x.min() for x in xs), min(x.max() for x in xs)


def compression_segments(sim_curves, rec_curves) -> list[Segment]:
    check_replicates(sim_curves, rec_curves, what="compression curve")
    curves = [*sim_curves, *rec_curves]
    m = len(sim_curves)

    def seg(name, words, unit, fn, grid_of=None, step_of=None, **kw):
        vals = np.array([fn(c) for c in curves])
        if step_of is not None:  # a quantised value: the largest sampling step of each side
            steps = np.array([step_of(c) for c in curves])
            kw.update(sim_step=float(steps[:m].max()), rec_step=float(steps[m:].max()))
        sc = rc = None
        if grid_of is not None:
            xs, ys = zip(*(grid_of(c) for c in curves))
            lo, hi = _common(xs)
            if hi > lo:
                _, g = on_grid(list(xs), list(ys), lo, hi)
                sc, rc = g[:m], g[m:]
        return Segment("compression", name, words, unit, vals[:m], vals[m:], sc, rc, **kw)

    def press(c):
        _, d, f = _phase(c, "press")
        return d, f

    out = [seg("loading slope", f"force/displacement slope between {LOW:.0%} and {HIGH:.0%} of the peak force",
               "N/m", _loading, press, up="stiffer", down="softer"),
           seg("peak force", "largest force in the press phase", "N", lambda c: float(_phase(c, "press")[2].max()))]
    has = lambda name: all((np.asarray(c.phase) == name).sum() >= 2 for c in curves)  # noqa: E731
    if has("hold"):
        def hold(c):
            t, _, f = _phase(c, "hold")
            return t - t[0], f / _hold_ends(f)[0]
        out.append(seg("force decay during the hold", "fraction of the force lost while the ram is held still "
                       f"(mean force over the hold's first and last {HOLD_WINDOW:.0%})",
                       "1", _decay, hold, up="relaxing more", down="relaxing less"))
    if has("hold") and has("unload"):
        def unload(c):
            _, d, f = _phase(c, "unload")
            return d[0] - d, f / f[0]  # abscissa increases as the ram retracts
        out.append(seg("unloading slope", "fraction of the unloading force lost per metre of ram retraction", "1/m",
                       _unloading, unload, up="stiffer", down="softer"))
        out.append(seg("springback", "ram travel back until the mat carries no load", "m", _springback,
                       step_of=_springback_step,
                       up="springing back more", down="springing back less"))
    return out
