"""Measured curves from CSV: compression (time_s, displacement_m, force_N[, phase]) and bending
(displacement_m, stress_Pa). Every refusal names the file and the column (and the data row)."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.errors import UserError

MIN_CURVE_POINTS = 5  # fewer cannot carry a slope, a peak and a stretch after it
COMPRESSION_COLUMNS = ("time_s", "displacement_m", "force_N")
BENDING_COLUMNS = ("displacement_m", "stress_Pa")
PHASES = ("press", "hold", "unload")  # the lab's order: load, hold the ram still, retract
HOLD_TOLERANCE = 0.002  # of the displacement range: ram jitter while it is held still


@dataclass(frozen=True)
class BendingCurve:
    file: str
    displacement_m: np.ndarray = field(repr=False)
    stress_Pa: np.ndarray = field(repr=False)

    @property
    def peak_Pa(self) -> float:
        return float(self.stress_Pa.max())


@dataclass(frozen=True)
class CompressionCurve:
    file: str
    time_s: np.ndarray = field(repr=False)
    displacement_m: np.ndarray = field(repr=False)
    force_N: np.ndarray = field(repr=False)
    phase: np.ndarray = field(repr=False)  # 'press' | 'hold' | 'unload' per point
    phase_source: str = "column"  # 'column' (the file marks it) or 'inferred' (from displacement)

    def part(self, name: str) -> slice:
        idx = np.flatnonzero(self.phase == name)
        return slice(0, 0) if idx.size == 0 else slice(int(idx[0]), int(idx[-1]) + 1)


def read_table(path: Path, columns: tuple[str, ...], *, what: str, extra: tuple[str, ...] = ()) -> pd.DataFrame:
    """CSV with exactly the needed numeric columns present, finite, at least MIN_CURVE_POINTS rows."""
    if not path.is_file():
        raise UserError(f"{path}: {what} file not found")
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: not a readable CSV file ({exc}); expected columns {', '.join(columns)}") from None
    df = df.rename(columns=lambda c: str(c).strip())
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise UserError(f"{path}: missing column '{missing[0]}' (found {', '.join(map(str, df.columns)) or 'none'}); "
                        f"a {what} needs {', '.join(columns)}, SI units")
    unknown = [c for c in df.columns if c not in columns + extra]
    if unknown:
        raise UserError(f"{path}: unexpected column '{unknown[0]}'; a {what} has {', '.join(columns + extra)} only")
    if len(df) < MIN_CURVE_POINTS:
        raise UserError(f"{path}: {len(df)} data rows; a {what} needs at least {MIN_CURVE_POINTS} points")
    for col in columns:
        values = pd.to_numeric(df[col], errors="coerce").to_numpy(dtype=float)
        bad = ~np.isfinite(values)
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise UserError(f"{path}: column '{col}' has NaN or a non-number in data row {row + 1} "
                            f"({df[col].iloc[row]!r}); every point needs a finite {col}")
        df[col] = values
    return df


def _check_monotonic(values: np.ndarray, *, increasing: bool, path: Path, col: str, where: str, offset: int = 0) -> None:
    step = np.diff(values) if increasing else -np.diff(values)
    if (step < 0).any():
        i = int(np.flatnonzero(step < 0)[0])
        word = "decreases" if increasing else "increases"
        raise UserError(f"{path}: column '{col}' {word} at data row {offset + i + 2} "
                        f"({values[i]:.6g} -> {values[i + 1]:.6g}); it must not {word[:-1]} {where}")


def load_bending_curve(path: Path) -> BendingCurve:
    df = read_table(path, BENDING_COLUMNS, what="bending curve")
    d = df["displacement_m"].to_numpy()
    _check_monotonic(d, increasing=True, path=path, col="displacement_m", where="in a bending curve")
    if not np.ptp(d) > 0:
        raise UserError(f"{path}: column 'displacement_m' is constant; a bending curve needs a displacement range")
    return BendingCurve(str(path), d, df["stress_Pa"].to_numpy())


def infer_phases(d: np.ndarray) -> np.ndarray:
    """press up to the first point at the largest displacement, hold while the ram stays there,
    unload after the last such point. The tolerance is a fraction of the displacement range."""
    tol = HOLD_TOLERANCE * max(np.ptp(d), 1e-12)
    at_max = np.flatnonzero(d >= d.max() - tol)
    phase = np.full(d.size, "press", dtype=object)
    phase[at_max[0]:at_max[-1] + 1] = "hold"
    phase[at_max[-1] + 1:] = "unload"
    return phase


def load_compression_curve(path: Path) -> CompressionCurve:
    df = read_table(path, COMPRESSION_COLUMNS, what="compression curve", extra=("phase",))
    t, d, f = (df[c].to_numpy() for c in COMPRESSION_COLUMNS)
    if (np.diff(t) <= 0).any():
        i = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise UserError(f"{path}: column 'time_s' does not increase at data row {i + 2} ({t[i]:.6g} -> {t[i + 1]:.6g})")
    if "phase" in df.columns:
        phase = df["phase"].astype(str).str.strip().str.lower().to_numpy(dtype=object)
        bad = [i for i, p in enumerate(phase) if p not in PHASES]
        if bad:
            raise UserError(f"{path}: column 'phase' has {df['phase'].iloc[bad[0]]!r} in data row {bad[0] + 1}; "
                            f"use {', '.join(PHASES)}")
        order = np.array([PHASES.index(p) for p in phase])
        if (np.diff(order) < 0).any():
            i = int(np.flatnonzero(np.diff(order) < 0)[0])
            raise UserError(f"{path}: column 'phase' goes back from '{phase[i]}' to '{phase[i + 1]}' at data row "
                            f"{i + 2}; phases run press, hold, unload")
        source = "column"
    else:
        phase, source = infer_phases(d), "inferred"
    curve = CompressionCurve(str(path), t, d, f, phase, source)
    press, unload = curve.part("press"), curve.part("unload")
    if press.stop - press.start < MIN_CURVE_POINTS:
        raise UserError(f"{path}: column 'phase': the press phase has {press.stop - press.start} points; "
                        f"it needs at least {MIN_CURVE_POINTS}")
    _check_monotonic(d[press], increasing=True, path=path, col="displacement_m", where="during the press phase",
                     offset=press.start)
    _check_monotonic(d[unload], increasing=False, path=path, col="displacement_m",
                     where="during the unload phase", offset=unload.start)
    return curve
