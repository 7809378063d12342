"""Compare a simulated bending curve with a measured one (both `displacement_m, stress_Pa`).

  r2          coefficient of determination of the simulated curve as a prediction of the measured
              one, both linearly interpolated onto a common displacement grid (n points over the
              overlap of the two displacement ranges): R2 = 1 - SS_res / SS_tot, with
              SS_res = sum (meas - sim)^2 and SS_tot = sum (meas - mean(meas))^2. It can be negative
              (a prediction worse than the measured mean). Not symmetric: the measured curve is the
              reference.
  peak_error  relative error of the peak (the bending strength): (sim_peak - meas_peak) / meas_peak.
The paper gives only the measured peak (51,009 Pa); without a measured curve only peak_error is
computed (`compare_peak`).
"""
from __future__ import annotations

from dataclasses import dataclass, asdict

import numpy as np


@dataclass
class Comparison:
    r2: float | None
    peak_error: float
    sim_peak_Pa: float
    measured_peak_Pa: float
    grid_min_m: float | None = None
    grid_max_m: float | None = None
    n_grid: int | None = None

    def to_dict(self):
        return asdict(self)


def clean_curve(d, s):
    """Finite points sorted by displacement, repeated displacements merged (mean stress)."""
    d = np.asarray(d, dtype=float)
    s = np.asarray(s, dtype=float)
    ok = np.isfinite(d) & np.isfinite(s)
    d, s = d[ok], s[ok]
    order = np.argsort(d, kind="stable")
    d, s = d[order], s[order]
    # repeated displacements: keep the mean stress of each, so np.interp sees increasing x
    u, inv = np.unique(d, return_inverse=True)
    if len(u) != len(d):
        s = np.bincount(inv, weights=s) / np.bincount(inv)
        d = u
    if len(d) < 2:
        raise ValueError("a curve needs at least two points with different displacements")
    return d, s


def common_grid(d_sim, d_meas, n=200):
    lo = max(np.min(d_sim), np.min(d_meas))
    hi = min(np.max(d_sim), np.max(d_meas))
    if not hi > lo:
        raise ValueError(f"the curves do not overlap in displacement (sim {np.min(d_sim):.3g}.."
                         f"{np.max(d_sim):.3g} m, measured {np.min(d_meas):.3g}..{np.max(d_meas):.3g} m)")
    return np.linspace(lo, hi, int(n))


def r2_on_grid(d_sim, s_sim, d_meas, s_meas, n=200):
    ds, ss = clean_curve(d_sim, s_sim)
    dm, sm = clean_curve(d_meas, s_meas)
    x = common_grid(ds, dm, n)
    y_sim = np.interp(x, ds, ss)
    y_meas = np.interp(x, dm, sm)
    ss_res = float(np.sum((y_meas - y_sim) ** 2))
    ss_tot = float(np.sum((y_meas - y_meas.mean()) ** 2))
    if ss_tot == 0:
        raise ValueError("the measured curve is constant on the common grid: R2 undefined")
    return 1.0 - ss_res / ss_tot, x


def peak_error(sim_peak, measured_peak):
    if measured_peak == 0:
        raise ValueError("measured peak is zero")
    return (float(sim_peak) - float(measured_peak)) / float(measured_peak)


def compare_peak(sim_peak, measured_peak) -> Comparison:
    return Comparison(r2=None, peak_error=peak_error(sim_peak, measured_peak),
                      sim_peak_Pa=float(sim_peak), measured_peak_Pa=float(measured_peak))


def compare_curves(d_sim, s_sim, d_meas, s_meas, n=200) -> Comparison:
    r2, x = r2_on_grid(d_sim, s_sim, d_meas, s_meas, n)
    sp, mp = float(np.nanmax(s_sim)), float(np.nanmax(s_meas))
    return Comparison(r2=r2, peak_error=peak_error(sp, mp), sim_peak_Pa=sp, measured_peak_Pa=mp,
                      grid_min_m=float(x[0]), grid_max_m=float(x[-1]), n_grid=len(x))


def read_curve(path):
    """(displacement_m, stress_Pa) arrays of a CSV with those two columns (others ignored)."""
    import pandas as pd
    df = pd.read_csv(path)
    for col in ("displacement_m", "stress_Pa"):
        if col not in df.columns:
            raise ValueError(f"{path}: needs columns displacement_m, stress_Pa (has {list(df.columns)})")
    return df["displacement_m"].to_numpy(float), df["stress_Pa"].to_numpy(float)


def compare_files(sim_csv, measured_csv, n=200) -> Comparison:
    ds, ss = read_curve(sim_csv)
    dm, sm = read_curve(measured_csv)
    return compare_curves(ds, ss, dm, sm, n)
