"""Refinement ladders of a convergence study: the variants of a base profile (one knob refined at a
time, a list of factors = a ladder, coarse to fine) and what each variant costs."""
from __future__ import annotations

import math

from demcal.errors import UserError

BASE = "base"
# knobs with a floor in the schema: a refinement below it would not be a valid profile
KNOB_MINIMUM = {"stiffness_reduction": 1.0}


def refinement_factors(knob: str, spec) -> list[float]:
    """The factors of one knob's refinement ladder, coarse to fine (a number is a ladder of one).

    Each rung multiplies the base value; the rungs must move steadily away from it (strictly
    monotonic, all on the same side of 1), so that the last rung is the finest one tested.
    """
    factors = [spec] if isinstance(spec, (int, float)) else list(spec)
    where = f"convergence.refine_by.{knob}"
    if not factors or not all(isinstance(f, (int, float)) and f > 0 for f in factors):
        raise UserError(f"{where}: give a factor > 0 or a list of them, e.g. [0.3, 0.1] (got {spec!r})")
    if any(f == 1 for f in factors) or len({f < 1 for f in factors}) > 1:
        raise UserError(f"{where}: {factors}: every factor must refine in the same direction "
                        "(all < 1 or all > 1; 1 would repeat the base)")
    steps = [abs(math.log(f)) for f in factors]
    if any(b <= a for a, b in zip(steps, steps[1:])):
        raise UserError(f"{where}: {factors}: list the rungs coarse to fine, each further from 1 "
                        "than the one before (e.g. [0.3, 0.1])")
    return [float(f) for f in factors]


def variant_name(knob: str, rung: int) -> str:
    """Rung 1 keeps the knob's name (a one-factor refine_by); finer rungs are knob_2, knob_3..."""
    return knob if rung == 1 else f"{knob}_{rung}"


def variants(profile_settings: dict, refine_by: dict) -> dict[str, dict]:
    """{variant name: {knob: refined value}} for one base profile; "base" changes nothing.

    A knob the profile does not have is a config error; a rung at or below a knob's floor (e.g.
    stiffness_reduction 1: real stiffness) is clamped to it, and a rung equal to the base or to
    the rung before it is left out.
    """
    out: dict[str, dict] = {BASE: {}}
    for knob, spec in refine_by.items():
        if knob not in profile_settings:
            raise UserError(f"convergence.refine_by.{knob}: the profile has no such knob; "
                            f"its knobs are {sorted(profile_settings)}")
        base = float(profile_settings[knob])
        seen = {base}
        for rung, factor in enumerate(refinement_factors(knob, spec), start=1):
            value = max(base * factor, KNOB_MINIMUM.get(knob, -math.inf))
            if value not in seen:
                out[variant_name(knob, rung)] = {knob: value}
                seen.add(value)
    return out


# How the cost of one run grows as a knob is refined: cost ~ (base value / refined value)**exponent.
# Upper bounds of what the tiny ladders measured (docs/profiles-and-convergence.md): lift factor 30 ->
# 10 -> 3 cost 2.8x and 3.2x (the lift's simulated time ~ 1/speed), half the dt_safety 1.8x,
# stiffness 100 -> 1 12x wall (dt ~ k**-0.5), particle_scale 0.8 2.2x (count ~ s**-3, dt ~ s).
# geometry_scale is not measured: count ~ g**3 and the lift distance ~ g.
COST_EXPONENT = {"lift_speed_factor": 1.0, "dt_safety": 1.0, "stiffness_reduction": 0.5,
                 "particle_scale": 4.0, "geometry_scale": -4.0}


def cost_multiplier(profile_settings: dict, knobs: dict) -> float:
    """Factor by which the variant `knobs` of a profile costs more than the profile itself
    (>= 1 for a refinement; a knob without a cost rule counts as 1): it scales the job's time
    limit, so that a lab-speed rung is not killed at the base profile's limit on SLURM."""
    factor = 1.0
    for knob, value in knobs.items():
        exponent = COST_EXPONENT.get(knob)
        if exponent is not None:
            factor *= (float(profile_settings[knob]) / float(value)) ** exponent
    return factor
