"""Optimisation to the measured 37.36 deg and the Derringer-Suich forms."""
import numpy as np
import pandas as pd
import pytest

from paper_digits import RESPONSE
from demcal.errors import UserError
from demcal.stats import desirability as de

TARGET = 37.36


@pytest.fixture(scope="module")
def problem(bbd):
    fits = {RESPONSE: bbd["reduced"]}
    goals = [de.target_goal(bbd["reduced"], TARGET)]
    return fits, bbd["factors"], goals


def test_every_solution_hits_target(problem):
    fits, factors, goals = problem
    sol = de.optimise(fits, factors, goals, n_starts=48, seed=1, min_desirability=0.999)
    assert len(sol) > 5, "a set of solutions, not one point"
    assert np.all(np.abs(sol[f"predicted_{RESPONSE}"] - TARGET) <= 0.01)
    # the predictions are the reduced model's, recomputed independently here
    coded = sol[[f"coded_{n}" for n in factors["factor"]]].set_axis(list(factors["factor"]), axis=1)
    assert np.all(np.abs(fits[RESPONSE].predict(coded) - TARGET) <= 0.01)
    assert list(sol["rank"]) == list(range(1, len(sol) + 1))
    assert (np.diff(sol["desirability"]) <= 1e-9).all(), "ranked by desirability"
    # distinct: pairwise coded distance at least min_distance
    c = coded.to_numpy()
    dist = np.linalg.norm(c[:, None] - c[None], axis=-1) + np.eye(len(c)) * 9
    assert dist.min() >= 0.1
    assert np.allclose(sol["X4"], 0.2), "X4 has no term: held at its centre"


def test_paper_optimum_desirability(problem, study):
    fits, factors, goals = problem
    opt = {k: float(study["optimum"][k]) for k in ("X4", "X6", "X9", "X10")}
    row = de.evaluate(fits, factors, goals, opt).iloc[0]
    assert row["desirability"] >= 0.99
    assert abs(row[f"predicted_{RESPONSE}"] - TARGET) < 0.05


def test_written_solutions_and_note(reanalysis):
    out, result = reanalysis
    sol = pd.read_csv(out / "optimum_solutions.csv")
    for col in ("X4", "X6", "X9", "X10", f"predicted_{RESPONSE}", "desirability"):
        assert col in sol
    assert np.all(np.abs(sol[f"predicted_{RESPONSE}"] - TARGET) <= 0.01)
    note = (out / "optimum_note.txt").read_text()
    assert "cannot pin 4 factors" in note and "X4 has no term" in note


def test_derringer_suich_forms():
    g = de.Goal("y", "target", 30, 44, target=37, weight=1, weight_high=2)
    assert np.allclose(g.d([30, 33.5, 37, 40.5, 44, 50]), [0, 0.5, 1, 0.25, 0, 0])
    assert np.allclose(de.Goal("y", "maximize", 0, 10, weight=2).d([-1, 5, 11]), [0, 0.25, 1])
    assert np.allclose(de.Goal("y", "minimize", 0, 10).d([-1, 5, 11]), [1, 0.5, 0])
    assert np.allclose(de.Goal("y", "in_range", 0, 10).d([-1, 5, 11]), [0, 1, 0])
    with pytest.raises(UserError):
        de.Goal("y", "target", 0, 10, target=12)
    with pytest.raises(UserError):
        de.Goal("y", "sideways", 0, 10)


def test_half_width_band_and_importance(bbd):
    fits = {RESPONSE: bbd["reduced"]}
    g = de.target_goal(bbd["reduced"], TARGET, half_width=0.5)
    assert (g.low, g.high) == (TARGET - 0.5, TARGET + 0.5)
    # two goals: target on the response, minimise X9 (actual units) with lower importance
    goals = [g, de.Goal("X9", "minimize", 0.5, 1.5, importance=1)]
    sol = de.optimise(fits, bbd["factors"], goals, n_starts=24, seed=2)
    best = sol.iloc[0]
    assert best["desirability"] > 0.5 and abs(best[f"predicted_{RESPONSE}"] - TARGET) < 0.5
    with pytest.raises(UserError, match="outside the observed"):
        de.target_goal(bbd["reduced"], 60.0)
