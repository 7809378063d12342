"""Which of the target-hitting optima to verify (config optimisation.choose)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from demcal.errors import UserError


def choose_optimum(solutions: pd.DataFrame, names: list[str], how: str) -> pd.Series:
    if solutions.empty:
        raise UserError("optimisation: no setting in the design box hits the target (see optimum_note.txt); "
                        "widen response_surface.ranges or check optimisation.target_deg")
    dist = np.sqrt((solutions[[f"coded_{n}" for n in names]] ** 2).sum(axis=1))
    sol = solutions.assign(distance_to_center=dist)
    if how == "nearest_center":
        i = sol["distance_to_center"].idxmin()
    elif how == "highest_desirability":
        i = sol.sort_values(["desirability", "distance_to_center"], ascending=[False, True]).index[0]
    else:
        raise UserError(f"optimisation.choose: unknown rule {how!r}")
    return sol.loc[i]
