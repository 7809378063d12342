"""Paper-style tables: a CSV written also as Markdown (Tables 2, 3, 5, 6, 7 and the report's)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd


def _fmt(v):
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            return ""
        return f"{v:.4g}" if abs(v) < 1e-3 and v != 0 else f"{v:.4f}".rstrip("0").rstrip(".")
    return str(v)


def to_markdown(df: pd.DataFrame, title: str = "") -> str:
    cols = list(df.columns)
    lines = ([f"**{title}**", ""] if title else []) + ["| " + " | ".join(cols) + " |",
                                                       "|" + "---|" * len(cols)]
    for _, r in df.iterrows():
        lines.append("| " + " | ".join(_fmt(r[c]) for c in cols) + " |")
    return "\n".join(lines) + "\n"


def paper_table(df: pd.DataFrame, csv_path, title: str) -> None:
    csv_path = Path(csv_path)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(csv_path, index=False)
    csv_path.with_suffix(".md").write_text(to_markdown(df, title))
