"""Experimental designs in coded units: generation, validation, coding and run order.

Every design is a ``pandas.DataFrame`` with one column per factor (``X1``, ``X2``, ... unless
``names`` gives other factor ids, see ``demcal.stats.rsm``) holding coded levels; the run order is
the row order.

Sources and where they differ from the classic published tables
----------------------------------------------------------------
* **Plackett-Burman** is built here from the generators of Plackett & Burman (1946, Biometrika 33,
  305-325) for N = 8, 12, 16, 20, 24: the first row is the published generator, rows 2..N-1 are its
  cyclic shifts (each row shifted one place to the right) and the last row is all -1.  k factors take
  the first k columns; the remaining N-1-k columns are dummy columns whose contrasts estimate error.
  pyDOE3 ``pbdesign`` is *not* used because its matrices are not the classic ones: it builds them from
  Hadamard matrices (Sylvester doubling for N = 8, 16; Paley for 12, 20; 12x2 for 24), so its
  16-run design is not cyclic at all, its 12/20-run rows are a different cyclic arrangement with a
  different generator, and its extra row is all **+1** instead of all -1.  Both are orthogonal and
  balanced, so the statistics are the same, but run numbers do not match published tables.
* **Box-Behnken** for 3, 4 and 5 factors is pyDOE3 ``bbdesign`` (all factor pairs at +-1, the others
  at 0), which matches Box & Behnken (1960) run for run (12/24/40 edge points).  For 6 and 7 factors
  pyDOE3 again uses all pairs (60 and 84 edge points), whereas the classic designs (Box & Behnken 1960,
  Design-Expert, NIST handbook) use balanced blocks of three factors at +-1: 48 and 56 edge points.
  Those two are built here from the published blocks.  Default centre points follow Design-Expert
  (3 factors: 5 -> 17 runs, 4: 5 -> 29, 5: 6 -> 46, 6: 6 -> 54, 7: 6 -> 62); any count may be given.
* **Central composite** designs are pyDOE3 ``ccdesign``: full 2^k factorial + 2k axial points; face
  centred (alpha = 1, ``face="ccf"``) or rotatable (alpha = (2^k)^(1/4), ``face="ccc"``).  pyDOE3
  splits centre points between factorial and axial blocks; here all of them go to the end.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pandas as pd

from demcal.errors import UserError

# Plackett & Burman (1946) first rows; "+" = +1, "-" = -1.
PB_GENERATORS = {
    8: "+++-+--",
    12: "++-+++---+-",
    16: "++++-+-++--+---",
    20: "++--++++-+-+----++-",
    24: "+++++-+-++--++--+-+----",
}

# Classic Box-Behnken blocks for 6 and 7 factors (0-based factor indices, each block at 2^3 points).
BBD_BLOCKS = {
    6: [(0, 1, 3), (1, 2, 4), (2, 3, 5), (0, 3, 4), (1, 4, 5), (0, 2, 5)],
    7: [(3, 4, 5), (0, 5, 6), (1, 4, 6), (0, 1, 3), (2, 3, 6), (0, 2, 4), (1, 2, 5)],
}
BBD_DEFAULT_CENTER = {3: 5, 4: 5, 5: 6, 6: 6, 7: 6}

_TOL = 1e-9


def factor_names(k: int, start: int = 1) -> list[str]:
    return [f"X{i}" for i in range(start, start + k)]


# ----------------------------------------------------------------------------- generation

def plackett_burman(n_factors: int, n_runs: int | None = None, names: list[str] | None = None,
                    dummy_prefix: str = "D") -> pd.DataFrame:
    """Classic PB design; factors on the first columns, leftover columns named D1, D2, ... (dummies).

    ``n_runs`` defaults to the smallest of 8..24 that holds ``n_factors`` (N - 1 >= k).
    """
    if n_runs is None:
        fits = [n for n in sorted(PB_GENERATORS) if n - 1 >= n_factors]
        if not fits:
            raise UserError(f"Plackett-Burman: {n_factors} factors need more than 24 runs")
        n_runs = fits[0]
    if n_runs not in PB_GENERATORS:
        raise UserError(f"Plackett-Burman: N must be one of {sorted(PB_GENERATORS)}, got {n_runs}")
    if not 1 <= n_factors <= n_runs - 1:
        raise UserError(f"Plackett-Burman N={n_runs} holds 1..{n_runs - 1} factors, got {n_factors}")
    gen = np.array([1 if c == "+" else -1 for c in PB_GENERATORS[n_runs]])
    rows = [np.roll(gen, i) for i in range(n_runs - 1)] + [-np.ones(n_runs - 1, dtype=int)]
    mat = np.vstack(rows).astype(int)
    names = list(names) if names else factor_names(n_factors)
    if len(names) != n_factors:
        raise UserError(f"Plackett-Burman: {len(names)} names for {n_factors} factors")
    dummies = [f"{dummy_prefix}{i}" for i in range(1, n_runs - n_factors)]
    return pd.DataFrame(mat, columns=names + dummies)


def box_behnken(n_factors: int, center: int | None = None, names: list[str] | None = None) -> pd.DataFrame:
    """Box-Behnken design for 3..7 factors with ``center`` centre points at the end."""
    if n_factors not in BBD_DEFAULT_CENTER:
        raise UserError(f"Box-Behnken: 3..7 factors supported, got {n_factors}")
    center = BBD_DEFAULT_CENTER[n_factors] if center is None else int(center)
    if center < 0:
        raise UserError("Box-Behnken: centre points must be >= 0")
    if n_factors in BBD_BLOCKS:
        edge = []
        for block in BBD_BLOCKS[n_factors]:
            for signs in itertools.product((-1, 1), repeat=len(block)):
                row = np.zeros(n_factors)
                row[list(block)] = signs
                edge.append(row)
        edge = np.array(edge)
    else:
        from pyDOE3 import bbdesign
        edge = bbdesign(n_factors, center=0)
    mat = np.vstack([edge, np.zeros((center, n_factors))])
    names = list(names) if names else factor_names(n_factors)
    return pd.DataFrame(mat.astype(int), columns=names)


def ccd_alpha(n_factors: int, kind: str) -> float:
    """Axial distance: 1 for face centred, (2^k)^(1/4) for rotatable (full factorial core)."""
    if kind == "face":
        return 1.0
    if kind == "rotatable":
        return float((2 ** n_factors) ** 0.25)
    raise UserError(f"CCD kind must be 'face' or 'rotatable', got {kind!r}")


def central_composite(n_factors: int, kind: str = "face", center: int = 6,
                      names: list[str] | None = None) -> pd.DataFrame:
    """Face-centred or rotatable CCD: 2^k factorial + 2k axial points + ``center`` centre points."""
    from pyDOE3 import ccdesign
    if n_factors < 2:
        raise UserError("CCD needs at least 2 factors")
    face = {"face": "ccf", "rotatable": "ccc"}.get(kind)
    if face is None:
        raise UserError(f"CCD kind must be 'face' or 'rotatable', got {kind!r}")
    mat = ccdesign(n_factors, center=(0, 0), alpha="rotatable", face=face)
    mat = np.vstack([mat, np.zeros((center, n_factors))])
    names = list(names) if names else factor_names(n_factors)
    return pd.DataFrame(mat, columns=names)


# ----------------------------------------------------------------------------- validation

@dataclass
class DesignCheck:
    ok: bool
    problems: list[str]


def _pairs(cols, predicate):
    return [(a, b) for a, b in itertools.combinations(cols, 2) if predicate(a, b)]


def check_design(design: pd.DataFrame, kind: str, columns: list[str] | None = None) -> DesignCheck:
    """Check levels, balance and orthogonality of the main-effect columns.

    kind: ``"pb"`` (two-level screening), ``"bbd"`` (levels -1/0/+1) or ``"ccd"`` (adds +-alpha).
    Returns every problem found, each naming the offending columns.
    """
    cols = list(columns) if columns is not None else list(design.columns)
    x = design[cols].astype(float)
    problems: list[str] = []
    n = len(x)
    if kind == "pb":
        allowed = {-1.0, 1.0}
    elif kind == "bbd":
        allowed = {-1.0, 0.0, 1.0}
    elif kind == "ccd":
        axial = x.abs().max().max()
        allowed = {-axial, -1.0, 0.0, 1.0, axial}
    else:
        raise ValueError(f"unknown design kind {kind!r}")
    bad_levels = [c for c in cols if not all(any(abs(v - a) < 1e-6 for a in allowed) for v in x[c])]
    if bad_levels:
        problems.append(f"columns {_join(bad_levels)} have levels other than "
                        f"{sorted(round(a, 4) for a in allowed)}")
    # Identical (or sign-flipped) columns are the typical transcription fault: name them first.
    dup = _pairs(cols, lambda a, b: np.allclose(x[a], x[b]) or np.allclose(x[a], -x[b]))
    for a, b in dup:
        how = "identical" if np.allclose(x[a], x[b]) else "the negative of each other"
        problems.append(f"columns {a} and {b} are {how}")
    # Balance: every column sums to zero (two-level: as many +1 as -1 runs).
    unbalanced = [c for c in cols if abs(x[c].sum()) > 1e-6]
    if unbalanced:
        problems.append(f"columns {_join(unbalanced)} are not balanced (level sums "
                        + ", ".join(f"{c}={x[c].sum():g}" for c in unbalanced) + ")")
    # Orthogonality of main-effect columns (dot product zero); duplicates already reported.
    nonorth = [p for p in _pairs(cols, lambda a, b: abs(float(x[a] @ x[b])) > 1e-6) if p not in dup]
    if nonorth:
        problems.append("columns not orthogonal: " + ", ".join(
            f"{a}-{b} (dot {float(x[a] @ x[b]):g})" for a, b in nonorth))
    if kind == "pb" and n > 0 and n % 4 != 0:
        problems.append(f"{n} runs: a Plackett-Burman design has a multiple of 4 runs")
    return DesignCheck(ok=not problems, problems=problems)


def validate_design(design: pd.DataFrame, kind: str, columns: list[str] | None = None,
                    source: str = "design") -> pd.DataFrame:
    """Raise UserError naming the offending columns if ``check_design`` finds anything."""
    check = check_design(design, kind, columns)
    if not check.ok:
        label = {"pb": "Plackett-Burman", "bbd": "Box-Behnken", "ccd": "central composite"}[kind]
        raise UserError(f"{source}: not a valid {label} design: " + "; ".join(check.problems))
    return design


def _join(cols):
    return ", ".join(cols)


# ----------------------------------------------------------------------------- coding

def coded_to_actual(coded: pd.DataFrame, factors: pd.DataFrame) -> pd.DataFrame:
    """Actual = centre + coded * half-range; ``factors`` has columns factor, low, high."""
    out = coded.copy()
    for _, f in factors.iterrows():
        if f["factor"] in out:
            c, h = (f["low"] + f["high"]) / 2, (f["high"] - f["low"]) / 2
            out[f["factor"]] = c + out[f["factor"]].astype(float) * h
    return out


def actual_to_coded(actual: pd.DataFrame, factors: pd.DataFrame) -> pd.DataFrame:
    """Coded = (actual - centre) / half-range."""
    out = actual.copy()
    for _, f in factors.iterrows():
        if f["factor"] in out:
            c, h = (f["low"] + f["high"]) / 2, (f["high"] - f["low"]) / 2
            out[f["factor"]] = (out[f["factor"]].astype(float) - c) / h
    return out


# ----------------------------------------------------------------------------- run order

def randomise(design: pd.DataFrame, seed: int) -> pd.DataFrame:
    """Seeded random run order; keeps the standard-order index in column ``std_order`` (1-based)."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(design))
    out = design.iloc[order].reset_index(drop=True)
    out.insert(0, "std_order", order + 1)
    out.insert(0, "run", np.arange(1, len(out) + 1))
    return out
