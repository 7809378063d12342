"""The located rows as the vectors decide.py weighs: one entry per segment that can be weighed
(its standardised-residual row has a finite difference and a positive standard error), with the
baseline sensitivities and the mechanism signatures lined up on the same segments.

Pure functions on row dicts (demcal.diagnose.locate rows, demcal.diagnose.signatures rows), so the
bookkeeping is tested without YADE.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from demcal.diagnose.locate import RESIDUAL

# recorded segment -> the paired runs' segment of the same quantity (a bending strength recorded
# without its curve is the curve's peak)
ALIAS = {("bending", "strength"): ("bending", "peak")}
TESTS = ("pile", "compression", "bending")


@dataclass
class Table:
    keys: list[tuple[str, str]]  # (test, segment)
    residual: np.ndarray  # recorded - simulated mean
    se: np.ndarray
    flagged: np.ndarray  # bool: any of the segment's rows flagged (level or shape)
    left_out: list[str]  # segments not weighed, and why

    @property
    def names(self) -> list[str]:
        return [f"{t}: {s}" for t, s in self.keys]

    def mask(self, test: str) -> np.ndarray:
        return np.array([t == test for t, _ in self.keys], bool)


def table(rows: list[dict]) -> Table:
    flagged_keys = {(r["test"], r["segment"]) for r in rows if r["flagged"]}
    keys, r, se, left = [], [], [], []
    for row in rows:
        if row["test_kind"] != RESIDUAL:
            continue
        key = (row["test"], row["segment"])
        d, s = row.get("difference", math.nan), row.get("se", math.nan)
        if not (np.isfinite(d) and np.isfinite(s) and s > 0):
            left.append(f"{key[0]}: {key[1]} ({row.get('note') or 'no scatter: its standard error is 0'})")
            continue
        keys.append(key)
        r.append(d)
        se.append(s)
    return Table(keys, np.array(r, float), np.array(se, float),
                 np.array([k in flagged_keys for k in keys], bool), left)


def misfit(rows: list[dict], keys) -> dict:
    """Sum of squared standardised residuals over the given segments and over all weighed ones:
    the 'fit' numbers of diagnosis.json (lower is better; ~1 per segment is noise)."""
    t = table(rows)
    z2 = {k: (r / s) ** 2 for k, r, s in zip(t.keys, t.residual, t.se)}
    keys = [tuple(k) for k in keys]
    return {"flagged": float(sum(z2.get(k, 0.0) for k in keys)), "n_flagged": len(keys),
            "flagged_names": [f"{k[0]}: {k[1]}" for k in keys],
            "overall": float(sum(z2.values())), "n": len(z2),
            "per_segment": {f"{k[0]}: {k[1]}": float(v) for k, v in z2.items()}}


def line_up(t: Table, paired_rows: list[dict], value: str, scale: float = 1.0) -> tuple[np.ndarray, list[str]]:
    """One value per segment of the table from rows keyed by (test, segment) (signature rows, or
    sensitivity rows), times `scale`; a segment the rows lack or give no finite value is 0 (the
    mechanism or parameter does not act on that test, or a seed had no value there) and is named."""
    by_key = {(r["test"], r["segment"]): r for r in paired_rows}
    out, missing = np.zeros(len(t.keys)), []
    for i, key in enumerate(t.keys):
        row = by_key.get(key) or by_key.get(ALIAS.get(key, key))
        if row is None:
            continue
        v = float(row[value])
        if np.isfinite(v):
            out[i] = v * scale
        else:
            missing.append(f"{key[0]}: {key[1]}")
    return out, missing


def held_out_test(t: Table) -> str | None:
    """The test kept out of decide's second refit, by a rule fixed in advance: of the tests with
    weighed segments (at least two such tests), the one with the fewest flagged segments (it tests
    a prediction, not a fit); a tie goes to the later of pile, compression, bending."""
    tests = [x for x in TESTS if t.mask(x).any()]
    if len(tests) < 2:
        return None
    return min(reversed(tests), key=lambda x: int(t.flagged[t.mask(x)].sum()))
