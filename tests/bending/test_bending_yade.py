"""The compressed mat in real YADE, `tiny` profile: pressed, bonded, ejected whole, broken in
bending; stronger bonds give a higher peak; same seed, same result; a diverging run fails (exit 3,
no result.json).

Four YADE runs, two at a time (each ~30-45 s on one core): base (through the CLI), base again,
stronger bonds, and a diverging one.
"""
from __future__ import annotations

import copy
import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest
import yaml

from demcal.config import load_config

pytestmark = pytest.mark.yade

PROFILE, SEED = "tiny", 1


def _yade_available():
    try:
        from demcal.sim.yade_runner import yade_pythonpath
        yade_pythonpath()
        return Path("/usr/bin/python3").exists()
    except Exception:
        return False


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    if not _yade_available():
        pytest.skip("YADE (Debian package) not installed")
    from demcal.cli import main
    from demcal.sim.bending_cli import run_bending
    from demcal.sim.yade_runner import SimulationError
    root = tmp_path_factory.mktemp("bending")
    cfg = load_config()
    strong = copy.deepcopy(cfg)
    strong["bending_test"]["bonds"]["bond_factor"] *= 2.0
    bad = copy.deepcopy(cfg)
    bad["profiles"][PROFILE]["dt_safety"] = 50.0
    bad["bending_profiles"][PROFILE]["dt_safety"] = 50.0
    bad_cfg = root / "diverging.yaml"
    bad_cfg.write_text(yaml.safe_dump(bad))

    # a synthetic "measured" curve (linear rise to the paper's 51,009 Pa at 3 mm, then a drop)
    measured = root / "measured.csv"
    measured.write_text("displacement_m,stress_Pa\n0.0,0.0\n0.003,51009.0\n0.004,20000.0\n")

    def base():
        rc = main(["bending", "--profile", PROFILE, "--seed", str(SEED), "--measured-curve", str(measured),
                   "--out", str(root / "base")])
        return rc, json.loads((root / "base" / "result.json").read_text()) if rc == 0 else None

    def again():
        return run_bending(cfg, PROFILE, SEED, {}, root / "again")

    def stronger():
        return run_bending(strong, PROFILE, SEED, {}, root / "strong")

    def diverging():
        rc = main(["bending", "--config", str(bad_cfg), "--profile", PROFILE, "--seed", str(SEED),
                   "--out", str(root / "diverging")])
        err = None
        try:
            run_bending(bad, PROFILE, SEED, {}, root / "diverging2")
        except SimulationError as exc:
            err = str(exc)
        return rc, err

    with ThreadPoolExecutor(max_workers=2) as pool:
        f_base, f_again = pool.submit(base), pool.submit(again)
        f_strong, f_div = pool.submit(stronger), pool.submit(diverging)
        out = {"base": f_base.result(), "again": f_again.result(), "strong": f_strong.result(),
               "diverging": f_div.result(), "root": root}
    return out


def test_mat_is_compressed_to_the_target_force(runs):
    rc, res = runs["base"]
    assert rc == 0
    sim = res["simulation"]
    target = res["parameters"]["bending"]["max_force"]
    assert res["max_compression_force_N"] >= target
    assert res["max_compression_force_N"] < 1.2 * target       # stopped at the target, no overshoot
    comp = pd.read_csv(runs["root"] / "base" / "compression.csv")
    assert {"time_s", "displacement_m", "force_N"} <= set(comp.columns)
    assert {"compress", "hold", "bonded-hold", "unload"} <= set(comp.phase)
    assert comp.time_s.is_monotonic_increasing
    assert sim["thickness_under_load_m"] < 0.8 * res["parameters"]["bending"]["fill_height"]
    assert res["springback_m"] >= 0.0
    assert comp.force_N.iloc[-1] == pytest.approx(0.0, abs=1e-3 * target)   # unloaded


def test_mat_is_bonded_and_ejected_whole(runs):
    _, res = runs["base"]
    sim = res["simulation"]
    assert sim["n_bonds"] > sim["n_particles"]
    assert sim["clusters_at_bonding"][0] == sim["n_particles"]          # one bonded cluster
    assert res["largest_cluster_fraction_after_ejection"] == 1.0        # nothing fell off
    assert max(res["ejection_dimension_change"]) < 0.03                 # shape kept within 3 %


def test_mat_breaks_in_bending_with_a_clear_peak(runs):
    _, res = runs["base"]
    sim = res["simulation"]
    assert res["failure_detected"]
    assert sim["bonds_broken_in_bending"] > 0
    curve = pd.read_csv(runs["root"] / "base" / "bending.csv")
    k = int(curve.stress_Pa.idxmax())
    peak = curve.stress_Pa.iloc[k]
    assert peak == pytest.approx(res["bending_strength_Pa"])
    assert 0 < k < len(curve) - 5                                       # a peak, then more curve
    assert curve.stress_Pa.iloc[-1] <= 0.6 * peak                       # followed by a drop
    assert curve.stress_Pa.iloc[k:].min() <= 0.6 * peak
    assert res["peak_displacement_m"] > 0
    # sigma = 3 F L / (2 b h^2)
    g = sim["bending_geometry"]
    assert peak == pytest.approx(3 * sim["peak_force_N"] * g["span_m"]
                                 / (2 * g["width_m"] * g["thickness_m"] ** 2), rel=1e-9)
    assert (runs["root"] / "base" / "mat.png").stat().st_size > 1000
    assert res["comparison"]["peak"]["peak_error"] == pytest.approx(
        (res["bending_strength_Pa"] - 51009.0) / 51009.0)


def test_cli_compares_with_a_measured_curve(runs):
    from demcal.bending.compare import compare_files
    _, res = runs["base"]
    cur = res["comparison"]["curve"]
    again = compare_files(runs["root"] / "base" / "bending.csv", runs["root"] / "measured.csv").to_dict()
    assert cur == pytest.approx(again)
    assert cur["r2"] <= 1.0 and cur["grid_min_m"] >= 0.0 and cur["grid_max_m"] <= 0.004 + 1e-12


def test_stronger_bonds_give_a_higher_peak(runs):
    _, base = runs["base"]
    strong = runs["strong"]
    assert strong["simulation"]["bond_strength_median_N"] == pytest.approx(
        2 * base["simulation"]["bond_strength_median_N"], rel=1e-9)
    assert strong["bending_strength_Pa"] > 1.3 * base["bending_strength_Pa"]


def test_same_seed_same_result(runs):
    _, base = runs["base"]
    again = runs["again"]
    for key in ("bending_strength_Pa", "peak_displacement_m", "max_compression_force_N", "springback_m"):
        assert again[key] == base[key]
    a = (runs["root"] / "base" / "bending.csv").read_bytes()
    b = (runs["root"] / "again" / "bending.csv").read_bytes()
    assert a == b
    a = (runs["root"] / "base" / "compression.csv").read_bytes()
    b = (runs["root"] / "again" / "compression.csv").read_bytes()
    assert a == b


def test_diverging_run_fails_with_exit_3_and_no_result(runs):
    """The CLI refuses dt_safety > 1 from a config file before simulating (schema, exit 2); the
    resolved parameters given straight to the YADE script must still fail as a diverged run."""
    rc, err = runs["diverging"]
    assert rc == 2
    assert not (runs["root"] / "diverging").exists()
    assert err is not None and "exit 3" in err
    assert not (runs["root"] / "diverging2" / "result.json").exists()
    assert not (runs["root"] / "diverging2" / "yade" / "result.json").exists()
    log = (runs["root"] / "diverging2" / "yade" / "log.txt").read_text()
    assert "SIMULATION FAILED" in log
