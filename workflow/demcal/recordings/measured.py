"""A measured quantity with its repeats, or only their mean and count when that is all that is printed."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from demcal.errors import UserError
from demcal.recordings.schema import MEASURED_KEYS, check_keys


@dataclass(frozen=True)
class Measured:
    mean: float
    n: int | None  # number of repeats behind the mean; None when the source does not say
    sd: float | None  # sample sd of the repeats; None when not known (fewer than 2 or not printed)
    repeats: tuple[float, ...] | None  # None when the individual repeats are not available
    notes: str = ""

    @property
    def has_noise(self) -> bool:
        """True when a replicate spread is known (repeats >= 2 or a printed sd with n >= 2)."""
        return self.sd is not None and (self.n or 0) >= 2


def _number(value, *, field: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise UserError(f"{source}: '{field}' must be a number, got {value!r}")
    if not math.isfinite(float(value)):
        raise UserError(f"{source}: '{field}' is {value} (NaN or infinite); give a finite number")
    return float(value)


def parse_measured(raw, *, field: str, source: str) -> Measured:
    """A bare number (one measurement), {repeats: [...]}, or {mean, n, sd} (a printed summary)."""
    if not isinstance(raw, dict):
        value = _number(raw, field=field, source=source)
        return Measured(value, 1, None, (value,))  # one measurement: no replicate spread
    check_keys(raw, MEASURED_KEYS, where=field, source=source)
    notes = str(raw.get("notes", ""))
    if "repeats" in raw:
        if "mean" in raw or "sd" in raw:
            raise UserError(f"{source}: '{field}' gives repeats and mean/sd: give one (the mean is computed)")
        reps = raw["repeats"]
        if not isinstance(reps, list) or not reps:
            raise UserError(f"{source}: '{field}.repeats' must be a non-empty list of numbers")
        vals = tuple(_number(v, field=f"{field}.repeats[{i}]", source=source) for i, v in enumerate(reps))
        if "n" in raw and raw["n"] != len(vals):
            raise UserError(f"{source}: '{field}.n' = {raw['n']} but {len(vals)} repeats are listed")
        sd = float(np.std(vals, ddof=1)) if len(vals) >= 2 else None
        return Measured(float(np.mean(vals)), len(vals), sd, vals, notes)
    if "mean" not in raw:
        raise UserError(f"{source}: '{field}' needs 'repeats' (a list) or 'mean' (with n, and sd if printed)")
    mean = _number(raw["mean"], field=f"{field}.mean", source=source)
    n = raw.get("n")
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
        raise UserError(f"{source}: '{field}.n' must be a whole number >= 1 or null (unknown), got {n!r}")
    sd = raw.get("sd")
    sd = None if sd is None else _number(sd, field=f"{field}.sd", source=source)
    if sd is not None and sd < 0:
        raise UserError(f"{source}: '{field}.sd' = {sd} is negative")
    return Measured(mean, n, sd, None, notes)
