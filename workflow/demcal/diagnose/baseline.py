"""The baseline parameters a diagnosis may re-tune before it blames missing physics, and their
measured sensitivities.

A residual that re-tuning the calibrated parameters removes is a parameter error (issue 16), so
decide.py needs J: d(segment)/d(parameter) per coded unit, with the bounds each parameter may move
within. The parameters:
- the response-surface factors the calibration set (those with a calibrated level), coded as in
  the Box-Behnken design: one unit = half the factor's range, bounds = the range;
- the compaction bonds' `bending_test.bonds.force_factor` when a mat is compared (the bond rule's
  fitted share of the hold force, the other number the calibration fits): one unit = its calibrated
  value (a relative change), bounds /4 .. x4 (those of demcal twin's concealment).
J is a one-sided difference at STEP coded units (upwards, or downwards where that leaves the box),
on the diagnosis' own seeds (common random numbers: the packing cancels in the paired difference).
"""
from __future__ import annotations

import copy
from dataclasses import dataclass

from demcal.errors import UserError

STEP = 0.5  # coded units: a quarter of a factor's range, x1.5 of the force factor
FORCE_FACTOR = "force_factor"
FORCE_FACTOR_SPAN = 4.0


@dataclass(frozen=True)
class Parameter:
    name: str  # factor id (e.g. X9) or "force_factor"
    x0: float  # calibrated value (SI)
    unit: float  # SI change per coded unit
    lower: float  # coded bounds of the step from x0
    upper: float
    tests: tuple[str, ...]  # run kinds it acts on
    words: str

    @property
    def step(self) -> float:
        """The sensitivity run's coded step: up, unless that leaves the box."""
        return STEP if self.upper >= STEP else -STEP

    def value(self, coded: float) -> float:
        return self.x0 + coded * self.unit


def _factor_range(cfg: dict, name: str) -> tuple[float, float]:
    ranges = cfg.get("response_surface", {}).get("ranges") or {}
    f = cfg["factors"][name]
    r = ranges.get(name, f)
    return float(r["low"]), float(r["high"])


def baseline_parameters(cfg: dict, levels: dict, kinds, names=None) -> list[Parameter]:
    """The parameters to re-tune: `names` (factor ids and/or force_factor), else the calibrated
    factors (the response surface's, or the sequential search's) with a calibrated level, plus
    force_factor when a mat is compared."""
    if cfg.get("calibration", {}).get("method") == "sequential":
        from demcal.design.factors import sequential_factors
        calibrated = sequential_factors(cfg)
    else:
        calibrated = cfg.get("response_surface", {}).get("factors") or []
    rs = [f for f in calibrated if f in levels]
    default = rs + ([FORCE_FACTOR] if "bending" in kinds else [])
    out = []
    for name in (default if names is None else names):
        if name == FORCE_FACTOR:
            if "bending" not in kinds:
                raise UserError("--parameters force_factor: it acts only on the mat, and no mat is compared")
            ff = float(cfg["bending_test"]["bonds"]["force_factor"])
            if ff <= 0:
                raise UserError("bending_test.bonds.force_factor is 0: no bond share to re-tune; leave force_factor "
                                "out of --parameters")
            out.append(Parameter(FORCE_FACTOR, ff, ff, 1 / FORCE_FACTOR_SPAN - 1, FORCE_FACTOR_SPAN - 1, ("bending",),
                                 "compaction bonds' share of the hold force (bending_test.bonds.force_factor)"))
            continue
        if name not in cfg["factors"]:
            raise UserError(f"--parameters {name}: not a factor of the config (factors: {', '.join(cfg['factors'])}) "
                            f"nor {FORCE_FACTOR}")
        if name not in levels:
            raise UserError(f"--parameters {name}: the levels file gives it no calibrated value; re-tune only "
                            f"calibrated factors ({', '.join(sorted(levels))})")
        lo, hi = _factor_range(cfg, name)
        x0, half = float(levels[name]), (hi - lo) / 2
        f = cfg["factors"][name]
        out.append(Parameter(name, x0, half, (lo - x0) / half, (hi - x0) / half, ("repose", "bending"),
                             f"{f['pair']} {f['parameter']}"))
    return out


def applied(cfg: dict, levels: dict, params: list[Parameter], coded) -> tuple[dict, dict]:
    """(config, levels) with each parameter moved by its coded step (a sequence in params' order)."""
    cfg2, lv = cfg, dict(levels)
    for p, a in zip(params, coded):
        if a == 0:
            continue
        if p.name == FORCE_FACTOR:
            cfg2 = copy.deepcopy(cfg2) if cfg2 is cfg else cfg2
            cfg2["bending_test"]["bonds"]["force_factor"] = p.value(a)
        else:
            lv[p.name] = p.value(a)
    return cfg2, lv
