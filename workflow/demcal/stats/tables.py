"""CSV readers for factor tables and run tables, with errors that name file, row and column.

Rows are counted as data rows (row 1 = first line after the header); the file line is given too,
so a user can jump straight to it.  Everything is read as text first so that a non-numeric cell is
reported where it is, not as a pandas dtype surprise later.
"""
from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import pandas as pd

from demcal.errors import UserError
from demcal.stats.rsm import BLOCK, factor_name_problem

# Factor ids: any identifier (X4, fs, mu_s_RRS); demcal.stats.rsm.factor_name_problem has the rest
# of the rule (no ':', '*', '^', no X1X2-like concatenation).  X-numbered ids keep the paper's term
# names (X4X6, X4^2), and a run-table column that looks like one but is not in the factor table is
# reported as an unknown factor (any other extra column is just ignored).
FACTOR_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
LEGACY_FACTOR_RE = re.compile(r"^X\d+$")
RUN_COLUMN = "run"
PB_FACTOR_COLUMNS = ["factor", "parameter", "pair", "low", "high", "unit"]
BBD_FACTOR_COLUMNS = ["factor", "parameter", "pair", "low", "center", "high", "unit"]
DEFAULT_RESPONSE = "repose_angle_deg"


def _where(path, row, col):
    return f"{path}, row {row} (line {row + 1}), column '{col}'"


def _read_text(path) -> tuple[list[str], list[list[str]]]:
    p = Path(path)
    if not p.is_file():
        raise UserError(f"{path}: file not found")
    with p.open(newline="", encoding="utf-8-sig") as fh:
        rows = [r for r in csv.reader(fh)]
    rows = [r for r in rows if any(cell.strip() for cell in r)]  # blank lines are harmless
    if not rows:
        raise UserError(f"{path}: file is empty")
    header = [h.strip() for h in rows[0]]
    dupes = sorted({h for h in header if header.count(h) > 1})
    if dupes:
        raise UserError(f"{path}, header (line 1): duplicated column(s) {', '.join(dupes)}")
    body = rows[1:]
    for i, r in enumerate(body, start=1):
        if len(r) != len(header):
            raise UserError(f"{path}, row {i} (line {i + 1}): {len(r)} cells, header has {len(header)}")
    return header, body


def _number(path, row, col, text) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):  # also refuses 'nan' and 'inf', which float() would accept
        raise UserError(f"{_where(path, row, col)}: '{text}' is not a number")
    return value


def read_factors(path, kind: str = "pb") -> pd.DataFrame:
    """Read a factor table (table1_pb_factors.csv / table4_bbd_factors.csv layout).

    kind ``"pb"`` needs low/high; ``"bbd"`` also needs center (which must be the mid-range, because
    coding is linear between low and high).
    """
    required = BBD_FACTOR_COLUMNS if kind == "bbd" else PB_FACTOR_COLUMNS
    header, body = _read_text(path)
    missing = [c for c in required if c not in header and c != "unit"]
    if missing:
        raise UserError(f"{path}, header (line 1): missing column(s) {', '.join(missing)}")
    if not body:
        raise UserError(f"{path}: no factor rows")
    records, seen = [], {}
    numeric = [c for c in ("low", "center", "high") if c in required]
    for i, r in enumerate(body, start=1):
        rec = dict(zip(header, (cell.strip() for cell in r)))
        name = rec["factor"]
        problem = factor_name_problem(name)
        if problem is None and name == RUN_COLUMN:
            problem = f"factor name '{name}' is the run-number column of a run table; rename it"
        if problem:
            raise UserError(f"{_where(path, i, 'factor')}: {problem}")
        if name in seen:
            raise UserError(f"{_where(path, i, 'factor')}: factor '{name}' already defined in row {seen[name]}")
        seen[name] = i
        for c in numeric:
            rec[c] = _number(path, i, c, rec[c])
        if not rec["low"] < rec["high"]:
            raise UserError(f"{_where(path, i, 'high')}: low ({rec['low']:g}) must be below high ({rec['high']:g})")
        if "center" in numeric:
            mid = (rec["low"] + rec["high"]) / 2
            if abs(rec["center"] - mid) > 1e-9 * max(1.0, abs(mid)):
                raise UserError(f"{_where(path, i, 'center')}: center {rec['center']:g} is not the mid-range "
                                f"{mid:g} of low and high (coding is linear)")
        rec.setdefault("unit", "")
        records.append(rec)
    df = pd.DataFrame(records)
    if "center" not in df:
        df["center"] = (df["low"] + df["high"]) / 2
    return df[["factor", "parameter", "pair", "low", "center", "high", "unit"]]


def read_runs(path, factors: pd.DataFrame, response: str = DEFAULT_RESPONSE,
              max_level: float = 1.0) -> pd.DataFrame:
    """Read a coded run table: run, one column per factor in ``factors``, the response column, and
    optionally ``block`` (the seed replicate of a run: replicated designs are analysed in blocks).

    A factor column not in the factor table, a missing factor or response column, a non-numeric
    cell, or a coded level beyond +-``max_level`` stops with the file, row and column named.
    """
    header, body = _read_text(path)
    known = list(factors["factor"])
    for c in header:
        if LEGACY_FACTOR_RE.match(c) and c not in known:
            raise UserError(f"{path}, header (line 1), column '{c}': unknown factor (not in the factor "
                            f"table, which has {', '.join(known)})")
    missing = [f for f in known if f not in header]
    if missing:
        raise UserError(f"{path}, header (line 1): missing factor column(s) {', '.join(missing)}")
    if response in known:
        raise UserError(f"{path}: the response column '{response}' is also a factor in the factor table; "
                        "rename one of them")
    if response not in header:
        raise UserError(f"{path}, header (line 1): missing response column '{response}' "
                        f"(columns are {', '.join(header)}; choose another with --response)")
    if not body:
        raise UserError(f"{path}: no runs")
    rows = []
    for i, r in enumerate(body, start=1):
        rec = dict(zip(header, (cell.strip() for cell in r)))
        out = {"run": rec.get("run", str(i))}
        for c in known:
            v = _number(path, i, c, rec[c])
            if abs(v) > max_level + 1e-9:
                raise UserError(f"{_where(path, i, c)}: coded level {v:g} is outside "
                                f"[-{max_level:g}, {max_level:g}]")
            out[c] = v
        out[response] = _number(path, i, response, rec[response])
        if BLOCK in rec:  # the seed replicate a run belongs to (a block of the ANOVA)
            out[BLOCK] = rec[BLOCK]
        rows.append(out)
    return pd.DataFrame(rows)
