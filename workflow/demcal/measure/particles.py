"""Loader for the simulation's final particle state, particles.csv."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from demcal.errors import UserError

# SI metres; floor is z = 0, the lifted cylinder's axis is the z axis; clump_id -1 = free sphere
REQUIRED_COLUMNS = ("id", "x", "y", "z", "radius", "material", "clump_id")
_FLOAT_COLUMNS = ("x", "y", "z", "radius")
_INT_COLUMNS = ("id", "clump_id")


def load_particles(path: str | Path) -> pd.DataFrame:
    """Read and validate particles.csv; returns one row per sphere with the required columns."""
    path = Path(path)
    if not path.is_file():
        raise UserError(f"{path}: particle file not found (expected the simulation's particles.csv)")
    try:
        df = pd.read_csv(path, dtype={"material": str})
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise UserError(f"{path}: not a readable CSV file ({exc}); expected columns {','.join(REQUIRED_COLUMNS)}") from None
    return validate_particles(df, source=str(path))


def validate_particles(df: pd.DataFrame, *, source: str = "particles") -> pd.DataFrame:
    """Check columns, types and values of a particle table; returns a clean copy."""
    df = df.rename(columns=lambda c: str(c).strip())
    missing = [c for c in REQUIRED_COLUMNS if c not in df.columns]
    if missing:
        raise UserError(
            f"{source}: missing column(s) {', '.join(missing)}; found {', '.join(map(str, df.columns)) or 'none'}; "
            f"the file needs the header {','.join(REQUIRED_COLUMNS)}"
        )
    if len(df) == 0:
        raise UserError(f"{source}: no particles (header only); the simulation wrote an empty state")
    out = df.loc[:, list(REQUIRED_COLUMNS)].copy()
    for col in _FLOAT_COLUMNS + _INT_COLUMNS:
        values = pd.to_numeric(out[col], errors="coerce")
        bad = ~np.isfinite(values.to_numpy(dtype=float))
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise UserError(
                f"{source}: column '{col}' has a non-numeric or missing value in data row {row + 1} "
                f"({out[col].iloc[row]!r}); every particle needs a finite {col}"
            )
        out[col] = values.astype("int64") if col in _INT_COLUMNS else values.astype(float)
    if (out["radius"] <= 0).any():
        row = int(np.flatnonzero(out["radius"].to_numpy() <= 0)[0])
        raise UserError(f"{source}: column 'radius' must be > 0 (metres); data row {row + 1} has {out['radius'].iloc[row]}")
    out["material"] = out["material"].fillna("").astype(str)
    return out.reset_index(drop=True)
