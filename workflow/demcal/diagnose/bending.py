"""Bending-curve segments: initial stiffness, pre-peak, peak, post-peak softening. A curve is any
object with displacement_m and stress_Pa (demcal.recordings.curves.BendingCurve).

Initial stiffness: least-squares slope up to INITIAL of the curve's peak stress. Pre-peak: the
stress between that point and the peak, on a common displacement grid. Post-peak softening: the
least-squares slope after the peak (negative: the mat softens), and the stress against the
displacement past each curve's own peak.
"""
from __future__ import annotations

import numpy as np

from demcal.diagnose.segments import Segment, check_replicates, on_grid, slope

INITIAL = 0.3


def _arrays(c):
    return np.asarray(c.displacement_m, float), np.asarray(c.stress_Pa, float)


def _split(c):
    d, s = _arrays(c)
    i = int(np.argmax(s))
    first = np.flatnonzero(s[: i + 1] >= INITIAL * s[i])[0]
    return d, s, i, int(first)


def _stiffness(c):
    d, s, _, first = _split(c)
    return slope(d[: first + 1], s[: first + 1])


def _softening(c):
    d, s, i, _ = _split(c)
    return slope(d[i:], s[i:])


def bending_segments(sim_curves, rec_curves) -> list[Segment]:
    check_replicates(sim_curves, rec_curves, what="bending curve")
    curves = [*sim_curves, *rec_curves]
    m = len(sim_curves)
    split = [_split(c) for c in curves]

    def seg(name, words, unit, vals, xs=None, ys=None, lo=None, hi=None, **kw):
        vals = np.asarray(vals, float)
        sc = rc = None
        if xs is not None and hi > lo:
            _, g = on_grid(xs, ys, lo, hi)
            sc, rc = g[:m], g[m:]
        return Segment("bending", name, words, unit, vals[:m], vals[m:], sc, rc, **kw)

    ds = [d for d, *_ in split]
    ss = [s for _, s, *_ in split]
    lo0 = max(d[0] for d in ds)
    hi0 = min(d[first] for d, _, _, first in split)
    out = [seg("initial stiffness", f"stress/displacement slope up to {INITIAL:.0%} of the peak", "Pa/m",
               [_stiffness(c) for c in curves], ds, ss, lo0, hi0, up="stiffer", down="softer")]
    hi1 = min(d[i] for d, _, i, _ in split)
    grid_pre, pre = on_grid(ds, ss, hi0, hi1) if hi1 > hi0 else (None, None)
    out.append(Segment("bending", "pre-peak", f"mean stress from {INITIAL:.0%} of the peak to the peak", "Pa",
                       pre[:m].mean(axis=1) if pre is not None else np.full(m, np.nan),
                       pre[m:].mean(axis=1) if pre is not None else np.full(len(curves) - m, np.nan),
                       None if pre is None else pre[:m], None if pre is None else pre[m:]))
    out.append(seg("peak", "bending strength (peak stress)", "Pa", [s[i] for _, s, i, _ in split]))
    if all(d.size - i >= 3 for d, _, i, _ in split):
        past = [d[i:] - d[i] for d, _, i, _ in split]
        tail = [s[i:] for _, s, i, _ in split]
        out.append(seg("post-peak softening", "stress/displacement slope after the peak", "Pa/m",
                       [_softening(c) for c in curves], past, tail, 0.0, min(p[-1] for p in past),
                       up="softening less steeply", down="softening more steeply"))
    return out
