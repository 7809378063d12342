"""The refinement line: from the model's optimum along the direction the reduced quadratic says
moves the angle fastest, in coded units of the Box-Behnken factors, and the levels of a point on it."""
from __future__ import annotations

import numpy as np
import pandas as pd

from demcal.design.levels import run_level
from demcal.errors import UserError
from demcal.stats.rsm import term_factors


def gradient(coefficients: dict, factors: list[str], coded: dict) -> np.ndarray:
    """d(prediction)/d(coded factor) of a polynomial given by its coded coefficients, at `coded`."""
    g = np.zeros(len(factors))
    for term, b in coefficients.items():
        if term == "Intercept":
            continue
        fs = term_factors(term)
        for i, f in enumerate(factors):
            k = fs.count(f)
            if k:
                rest = np.prod([coded[o] for o in fs if o != f]) if len(set(fs)) > 1 else 1.0
                g[i] += b * k * coded[f] ** (k - 1) * rest
    return g


def refinement_line(models: dict, optimum: dict, factors: pd.DataFrame) -> dict:
    """{factors, start (coded), direction (unit), model_slope (deg per coded unit along it)}."""
    names = list(factors["factor"])
    coef = models["reduced"]["coefficients"]
    start = {n: float(optimum["coded"][n]) for n in names}
    g = gradient(coef, names, start)
    norm = float(np.linalg.norm(g))
    if not norm > 0:
        raise UserError("refine: the reduced model is flat at its optimum (zero gradient): no direction "
                        "to correct along; check the model (bbd_models.json)")
    return {"factors": names, "start": [start[n] for n in names], "direction": list(g / norm),
            "model_slope": norm}


def point_levels(line: dict, factors: pd.DataFrame, position: float) -> dict:
    """Actual levels (as a run receives them) of the point at `position` on the line, in the box."""
    f = factors.set_index("factor")
    coded = np.clip(np.asarray(line["start"]) + position * np.asarray(line["direction"]), -1.0, 1.0)
    out = {}
    for name, c in zip(line["factors"], coded):
        centre, half = (f.loc[name, "low"] + f.loc[name, "high"]) / 2, (f.loc[name, "high"] - f.loc[name, "low"]) / 2
        out[name] = run_level(centre + c * half)
    return out


def point_id(position: float) -> str:
    """A file-name id of a position on the line (same position, same id: its runs are reused)."""
    return f"s{position:+.6f}".replace("+", "p").replace("-", "m").replace(".", "_")


def position_of(pid: str) -> float:
    """The position a point id names (the inverse of :func:`point_id`, to 6 decimals)."""
    return float(pid[2:].replace("_", ".")) * (1.0 if pid[1] == "p" else -1.0)


def round_run_files(decision: dict, seeds: list[int]) -> list[str]:
    """The result.json files of the round a decision asked for: its point, n seeds of the list from
    its seed_offset (0: the first n, the one-setting rule; the pooled-line rule's rounds take the next)."""
    first = int(decision.get("seed_offset", 0))
    chosen = seeds[first: first + decision["n_seeds"]]
    if len(chosen) < decision["n_seeds"]:
        raise ValueError(f"refine round {decision.get('round')}: seeds {first + 1}-{first + decision['n_seeds']} "
                         f"asked, the list has {len(seeds)} (calibration.max_runs / max_seeds)")
    return [f"results/refine/points/{decision['point']}/runs/{s}/result.json" for s in chosen]
