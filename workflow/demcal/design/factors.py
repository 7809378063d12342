"""The study's factors: which factor a stage varies, in which order, and its range (the paper's
Table 1 for the screen, Table 4 for the response surface)."""
from __future__ import annotations

import pandas as pd

from demcal.errors import UserError

BBD_MAX_FACTORS = 7


def in_config_order(cfg, names) -> list[str]:
    """`names` in the order the config's `factors` section lists them (Design-Expert keeps the
    order factors were entered in; with X1..Xn that is the numeric order)."""
    order = list(cfg["factors"])
    return sorted(names, key=order.index)


def pb_factor_names(cfg) -> list[str]:
    return list(cfg["screening"].get("factors") or list(cfg["factors"]))


def factor_table(cfg, names, stage: str) -> pd.DataFrame:
    """Table 1 (stage 'pb') / Table 4 (stage 'bbd', response_surface.ranges applied) layout."""
    ranges = cfg["response_surface"].get("ranges", {}) if stage == "bbd" else {}
    rows = []
    for n in names:
        f = cfg["factors"][n]
        low, high = (ranges[n]["low"], ranges[n]["high"]) if n in ranges else (f["low"], f["high"])
        rows.append({"factor": n, "parameter": f["parameter"], "pair": f["pair"], "low": float(low),
                     "center": (float(low) + float(high)) / 2, "high": float(high),
                     "unit": f.get("unit", "")})
    return pd.DataFrame(rows)


def sequential_factors(cfg) -> list[str]:
    """The factors calibration.method: sequential searches: its own list, else response_surface.factors."""
    return list(cfg["calibration"]["sequential"].get("factors") or cfg["response_surface"]["factors"])


def selected_factors(pb_significance_csv, cfg) -> list[str]:
    """Factors with p below screening.p_threshold, most significant first, at most 7 (BBD limit),
    returned in config order."""
    t = pd.read_csv(pb_significance_csv)
    thr = float(cfg["screening"]["p_threshold"])
    t = t[t["p"] < thr].sort_values("p")
    names = list(t["factor"])[:BBD_MAX_FACTORS]
    if len(names) < 3:
        raise UserError(f"screening: only {len(names)} factor(s) {names} have p < {thr:g}; a Box-Behnken "
                        "design needs 3: raise screening.p_threshold or list response_surface.factors")
    return in_config_order(cfg, names)
