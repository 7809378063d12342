"""Contact-level checks of the contact model in real YADE, one material pair at a time."""
from __future__ import annotations

import math

import numpy as np
import pytest

from yade_helpers import distinct_pair_values, probe_params, requires_yade, run_probe

pytestmark = [pytest.mark.yade, requires_yade]

PAIRS = ["RRS-RRS", "RHB-RRS", "RHB-RHB", "RRS-steel", "RHB-steel"]


@pytest.mark.parametrize("pair", PAIRS)
def test_two_body_restitution_within_3_percent(pair, tmp_path):
    params = distinct_pair_values(probe_params("restitution", pair))
    for values in params["pairs"].values():
        values["surface_energy"] = 0.0   # restitution is measured without cohesion, as in the lab
    res = run_probe(params, tmp_path)
    assert res["restitution_measured"] == pytest.approx(res["restitution_set"], rel=0.03)


@pytest.mark.parametrize("pair", PAIRS)
def test_pull_off_force_is_jkr_within_5_percent(pair, tmp_path):
    params = distinct_pair_values(probe_params("pull_off", pair))
    res = run_probe(params, tmp_path)
    r = res["radius"]
    r_eff = r if res["wall"] else r / 2          # sphere-plane: R* = R; equal spheres: R/2
    expected = 1.5 * math.pi * res["surface_energy"] * r_eff
    assert res["pull_off_force_N"] == pytest.approx(expected, rel=0.05)


@pytest.mark.parametrize("pair", PAIRS)
def test_rolling_sphere_stops_where_constant_torque_predicts(pair, tmp_path):
    params = distinct_pair_values(probe_params("rolling", pair, speed=0.05))
    res = run_probe(params, tmp_path)
    assert res["stop_distance_m"] == pytest.approx(res["predicted_stop_distance_m"], rel=0.03)


def test_each_factor_reaches_exactly_its_pair(tmp_path):
    """Changing one property of one pair changes that pair's contacts and no other."""
    base = distinct_pair_values(probe_params("pair_snapshot", "RRS-RRS"))
    ref = run_probe(base, tmp_path / "ref")["contacts"]
    watched = {"restitution": ("betan", "betas"), "static_friction": ("tangensOfFrictionAngle",),
               "rolling_friction": ("maxBendPl", "kr"), "surface_energy": ("adhesionForce",)}
    for pair in PAIRS:
        for prop, fields in watched.items():
            changed = distinct_pair_values(base)
            changed["pairs"][pair][prop] *= 1.5
            got = run_probe(changed, tmp_path / f"{pair}_{prop}")["contacts"]
            for other in PAIRS:
                for f, v in got[other].items():
                    if other == pair and f in fields:
                        assert v != pytest.approx(ref[other][f], rel=1e-9), (pair, prop, f)
                    else:
                        assert v == pytest.approx(ref[other][f], rel=1e-12), (pair, prop, other, f)


def test_yade_pull_off_curve_follows_the_stated_model(tmp_path):
    """What YADE computes is Hertz minus the constant JKR pull-off (the model whose error against
    JKR is stated in docs/physics.md), not something else."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "yade_scripts"))
    from demcal_yade import jkr

    params = probe_params("pull_off", "RRS-RRS")
    res = run_probe(params, tmp_path)
    m = params["materials"]["RRS"]
    e_eff = jkr.effective_modulus(m["young_modulus"], m["poisson_ratio"], m["young_modulus"], m["poisson_ratio"])
    r_eff = res["radius"] / 2
    gamma = res["surface_energy"]
    f_po = jkr.pull_off_force(gamma, r_eff)
    checked = 0
    press = params["probe"]["press_overlap"] * res["radius"]
    for d, f in zip(res["curve_overlap_m"], res["curve_force_N"]):
        # the last 30 % of the overlap is pulled slowly (the probe's design), so the viscous
        # part of the force is negligible there and the elastic-adhesive law shows alone
        if 0 < d < 0.29 * press:
            assert f == pytest.approx(jkr.model_force(d, gamma, r_eff, e_eff), rel=0.01, abs=0.01 * f_po)
            checked += 1
    assert checked > 100
