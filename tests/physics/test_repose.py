"""Cylinder-lifting repose runs in real YADE at the `tiny` profile (each at most ~60 s on a core).

One batch of runs (two at a time, one per core) feeds several checks: the mean angle over three
seeds rises from the low to the high level of X9 and of X6 (Table 1 ranges, other factors at
their baseline), and the geometric and image angles of every run agree within 2 deg.
"""
from __future__ import annotations

import json
import statistics
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from demcal.config import load_config
from demcal.sim.repose_cli import run_repose
from yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, pytest.mark.slow, requires_yade]

SEEDS = (1, 2, 3)


# X6 (RRS rolling friction) is varied with the surface energies X9, X10 at their low level: at the
# baseline cohesion a tiny-profile pile stands as a dome whatever its rolling friction.
BACKGROUND = {"X9": {}, "X6": {"X9": "low", "X10": "low"}}


def _cases(cfg):
    cases = []
    for fid in ("X9", "X6"):
        f = cfg["factors"][fid]
        others = {k: cfg["factors"][k][lvl] for k, lvl in BACKGROUND[fid].items()}
        for level_name, value in (("low", f["low"]), ("high", f["high"])):
            for seed in SEEDS:
                cases.append((fid, level_name, value, seed, tuple(sorted(others.items()))))
    return cases


@pytest.fixture(scope="module")
def factor_runs(tmp_path_factory):
    cfg = load_config()
    root = tmp_path_factory.mktemp("repose_runs")

    def one(case):
        fid, level_name, value, seed, others = case
        out = root / f"{fid}_{level_name}_s{seed}"
        return case, run_repose(cfg, "tiny", seed, {**dict(others), fid: value}, out)

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(one, _cases(cfg)))


@pytest.mark.parametrize("fid", ["X9", "X6"])
def test_mean_angle_rises_from_low_to_high_level(factor_runs, fid):
    mean = {lvl: statistics.mean(r["angle_deg"] for (f, lvl2, _, _, _), r in factor_runs.items()
                                 if f == fid and lvl2 == lvl) for lvl in ("low", "high")}
    print(f"{fid}: mean angle low {mean['low']:.2f} deg, high {mean['high']:.2f} deg")
    assert mean["high"] > mean["low"]


def test_geometric_and_image_angles_agree_within_2_deg(factor_runs):
    """Per run: the outline from exact geometry vs the same views through pixels and OpenCV."""
    diffs = {case[:4]: r["angle_deg"] - r["angle_image_deg"] for case, r in factor_runs.items()}
    print("geometric - image angle per run (deg):", {k: round(v, 2) for k, v in diffs.items()})
    for case, d in diffs.items():
        assert abs(d) <= 2.0, (case, d)


def test_result_has_the_promised_fields(factor_runs):
    r = next(iter(factor_runs.values()))
    for key in ("angle_deg", "angle_image_deg", "angle_left_deg", "angle_right_deg", "n_particles",
                "simulated_time_s", "wall_time_s", "seed", "profile", "parameters"):
        assert key in r


def test_same_seed_same_result(factor_runs, tmp_path):
    cfg = load_config()
    (fid, level_name, value, seed, others), first = next(iter(factor_runs.items()))
    again = run_repose(cfg, "tiny", seed, {**dict(others), fid: value}, tmp_path / "again")
    strip = lambda r: {k: v for k, v in r.items() if "wall_time" not in k and k != "simulation"}
    assert strip(again) == strip(first)
    timing = ("wall_time_s", "cpu_time_s")  # how long it took, not what it computed
    sim_a = {k: v for k, v in again["simulation"].items() if k not in timing}
    sim_b = {k: v for k, v in first["simulation"].items() if k not in timing}
    assert sim_a == sim_b
