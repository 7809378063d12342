"""Concealment: re-tune one baseline parameter until a headline number of the twin (mean repose
angle, bending peak) matches the un-modified model again within the seed noise.

`measure(x)` returns the twin's headline minus the baseline's at parameter value x and the
standard error of that gap (paired seeds: the same packing with and without the mechanism, so the
packing's own scatter mostly cancels). A secant loop on the gap, starting from the calibrated
value x0 with a stated prior slope (used only where the secant has none, or the wrong sign: a
noisy step must not send the parameter the wrong way), clipped to the parameter's bounds.
Stops when |gap| <= max(se, floor) (indistinguishable from the baseline with these seeds), at a
bound it cannot pass, or after max_steps re-tuned values; then the best value seen is kept.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Callable


@dataclass(frozen=True)
class Step:
    x: float
    gap: float  # twin - baseline headline
    se: float  # its standard error (paired seeds)
    tolerance: float  # max(se, floor): within it, concealed


@dataclass
class Concealed:
    parameter: str
    x0: float
    x: float  # the value kept
    converged: bool
    reason: str
    steps: list[Step] = field(default_factory=list)

    @property
    def final(self) -> Step:
        return min(self.steps, key=lambda s: abs(s.gap)) if not self.converged else self.steps[-1]

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "from": self.x0, "to": self.x, "converged": self.converged,
                "reason": self.reason, "gap": self.final.gap, "se": self.final.se,
                "tolerance": self.final.tolerance, "steps": [asdict(s) for s in self.steps]}


def secant_conceal(parameter: str, measure: Callable[[float], tuple[float, float]], x0: float, *,
                   prior_slope: float, bounds: tuple[float, float], floor: float, max_steps: int,
                   log=lambda msg: None) -> Concealed:
    """Re-tune x so that measure(x)'s gap vanishes within its noise (module docstring)."""
    if not prior_slope or not math.isfinite(prior_slope):
        raise ValueError("prior_slope must be a finite non-zero headline change per unit of the parameter")
    lo, hi = bounds

    def step(x):
        gap, se = measure(x)
        se = se if math.isfinite(se) else 0.0
        s = Step(float(x), float(gap), float(se), float(max(se, floor)))
        out.steps.append(s)
        log(f"{parameter} = {x:.6g}: gap {gap:+.4g} (se {se:.3g}, tolerance {s.tolerance:.3g})")
        return s

    out = Concealed(parameter, float(x0), float(x0), False, "")
    prev = None
    cur = step(x0)
    while True:
        if abs(cur.gap) <= cur.tolerance:
            out.x, out.converged = cur.x, True
            out.reason = "within the seed noise" if len(out.steps) > 1 else "within the seed noise at the calibrated value"
            return out
        if len(out.steps) > max_steps:
            break
        slope = prior_slope
        if prev is not None and cur.x != prev.x:
            secant = (cur.gap - prev.gap) / (cur.x - prev.x)
            if math.isfinite(secant) and secant * prior_slope > 0:
                slope = secant
        nxt = min(hi, max(lo, cur.x - cur.gap / slope))
        if nxt == cur.x:
            out.reason = f"at the bound {nxt:g} of {parameter}, the gap cannot close further"
            break
        prev, cur = cur, step(nxt)
    if not out.reason:
        out.reason = f"stopped after {max_steps} re-tuned value(s) without reaching the noise"
    out.x = out.final.x
    return out
