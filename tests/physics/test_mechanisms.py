"""The candidate mechanisms of the mismatch diagnosis, each against its closed form or cited model
in a two-body (or few-body) YADE probe (yade_scripts/mechanism_probe.py; docs/mechanisms.md).

The probes use the default study's RRS at full scale with Young's modulus / 100 (a 10x larger
time step; every law checked here is exact at any stiffness), with each mechanism's settings as
the venv writes them (schema defaults filled, demcal.sim.scaling.mechanism_entry at particle
scale 1 and stiffness reduction 1, i.e. the values are passed through as given)."""
from __future__ import annotations

import math

import pytest

from demcal.sim import yade_runner
from demcal.sim.scaling import mechanism_entry
from yade_helpers import probe_params, requires_yade

pytestmark = [pytest.mark.yade, requires_yade]

R = 2.5e-3


def mech_params(kind, mechanisms, **probe):
    p = probe_params(kind, "RRS-RRS", **probe)
    for m in p["materials"].values():
        m["young_modulus"] /= 100.0
    p["contact_model"]["mechanisms"] += [mechanism_entry(m, 1.0, 1.0) for m in mechanisms]
    p["probe"]["material"] = "RRS"
    return p


def run(params, out):
    return yade_runner.run_script("mechanism_probe.py", params, out, timeout=300)


def jkr_pull_off(params):
    return 1.5 * math.pi * params["pairs"]["RRS-RRS"]["surface_energy"] * R / 2


# --- capillary_bridges --------------------------------------------------------------------------
def willett(s, radius, volume, gamma, theta):
    sh = 0.5 * s * math.sqrt(radius / volume)
    return 2 * math.pi * radius * gamma * math.cos(theta) / (1 + 2.1 * sh + 10.0 * sh ** 2)


def rabinovich(s, radius, volume, gamma, theta):
    d = 0.5 * s * (-1 + math.sqrt(1 + 2 * volume / (math.pi * radius * s ** 2)))
    return 2 * math.pi * radius * gamma * math.cos(theta) / (1 + s / (2 * d))


@pytest.mark.parametrize("law, closed_form", [("willett", willett), ("rabinovich", rabinovich)])
def test_capillary_bridge_force_against_separation_and_rupture(law, closed_form, tmp_path):
    speed = 0.05
    params = mech_params("capillary", [{"name": "capillary_bridges", "law": law, "formation_period": 1}],
                         start_gap=2e-4, speed=speed, press_overlap=0.002)
    res = run(params, tmp_path)
    radius, volume = res["radius_derjaguin"], res["bridge_volume"]
    gamma, theta, s_c = res["surface_tension"], res["contact_angle_rad"], res["rupture_distance_m"]
    # Lian et al. 1993 and the moisture rule of the module docstring (6 %, share 0.05, 6 bridges)
    mass = 1130.0 * 4 / 3 * math.pi * R ** 3
    assert volume == pytest.approx(0.05 * 0.06 / 0.94 / 1000 * 2 * mass / 6, rel=1e-9)
    assert s_c == pytest.approx((1 + theta / 2) * volume ** (1 / 3), rel=1e-12)
    # apart but never touched (closer than S_c): no bridge, no force
    assert 0 < res["approach_min_gap_m"] < s_c and res["approach_max_force_N"] == 0.0
    sep, force, bridges = res["pull_separation_m"], res["pull_force_N"], res["pull_bridges"]
    # a force of step k acts at the positions before that step's move, i.e. sep[k-1]
    checked = 0
    for k in range(1, len(sep)):
        if sep[k - 1] > 0 and bridges[k] == 1:
            assert force[k] == pytest.approx(closed_form(sep[k - 1], radius, volume, gamma, theta), rel=1e-6)
            checked += 1
    assert checked > 100
    # right after the spheres part, the bridge pulls with 2 pi R gamma cos(theta)
    first = next(k for k in range(1, len(sep)) if sep[k - 1] > 0)
    assert force[first] == pytest.approx(2 * math.pi * radius * gamma * math.cos(theta), rel=0.02)
    # ruptures within one step's travel of S_c, and then pulls no more
    gone = next(k for k in range(1, len(sep)) if bridges[k] == 0)
    assert s_c < sep[gone - 1] <= s_c + 1.01 * speed * res["dt"]
    assert all(f == 0.0 for f in force[gone:]) and res["ruptured"] == 1


# --- consolidation_adhesion ---------------------------------------------------------------------
def test_pull_off_grows_with_largest_past_overlap_then_saturates(tmp_path):
    growth, cap = 20.0, 3e-3
    params = mech_params("consolidation", [{"name": "consolidation_adhesion", "growth": growth, "cap": cap}],
                         press_overlaps=[0.005, 0.02, 0.04, 0.08], speed=2e-3, pull_speed=2e-4)
    res = run(params, tmp_path)
    a0 = jkr_pull_off(params)
    for r in res["runs"]:
        expected = a0 + min(growth * r["delta_max_m"], cap)
        assert r["pull_off_N"] == pytest.approx(expected, rel=0.01), r
    assert growth * res["runs"][-1]["delta_max_m"] > cap       # the last one is on the cap


# --- hold_relaxation ----------------------------------------------------------------------------
def test_force_at_constant_overlap_decays_by_the_relaxation_law(tmp_path):
    alpha, tau = 0.3, 0.02
    params = mech_params("hold", [{"name": "hold_relaxation", "alpha": alpha, "tau": tau, "period": 1}],
                         press_overlap=0.02, speed=2e-3, hold_time=5 * tau, record_every=20)
    res = run(params, tmp_path)
    m = params["materials"]["RRS"]
    e_eff = m["young_modulus"] / (2 * (1 - m["poisson_ratio"] ** 2))
    kno0 = 4 / 3 * e_eff * math.sqrt(R / 2)              # Hertz: F = 4/3 E* sqrt(R*) delta^1.5
    a = res["adhesion_N"]
    assert a == pytest.approx(jkr_pull_off(params), rel=1e-9)
    t0 = res["hold_start_s"]
    for t, d, f in zip(res["hold_time_s"], res["hold_overlap_m"], res["hold_force_N"]):
        hertz = kno0 * (1 - alpha * (1 - math.exp(-(t - t0) / tau))) * d ** 1.5
        assert f + a == pytest.approx(hertz, rel=0.01)   # the law subtracts the JKR pull-off
    f_first, f_last = res["hold_force_N"][0] + a, res["hold_force_N"][-1] + a
    assert f_last / f_first == pytest.approx((1 - alpha * (1 - math.exp(-5))) /
                                             (1 - alpha * (1 - math.exp(-(res["hold_time_s"][0] - t0) / tau))), rel=0.01)
    # unloading a relaxed contact pulls back with no more than the JKR pull-off (+ viscous)
    assert min(res["unload_force_N"]) >= -1.05 * a


# --- agglomerates -------------------------------------------------------------------------------
def test_bonded_pair_holds_up_to_its_strength_then_breaks(tmp_path):
    strength = 0.01
    params = mech_params("bonded_pair", [{"name": "agglomerates", "bond_strength": strength, "lump_size": 2}],
                         pull_speed=2e-4)
    res = run(params, tmp_path)
    assert res["bonds"] == 1
    assert res["max_tensile_N"] == pytest.approx(strength, rel=0.01)
    assert res["force_after_break_N"] == 0.0
    assert res["new_contact_phys"] == ["MindlinPhys"]     # a broken bond that closes is Hertz-Mindlin


def test_lumps_form_with_the_requested_size(tmp_path):
    params = mech_params("lumps", [{"name": "agglomerates", "bond_strength": 0.05, "lump_size": 5,
                                    "lump_fraction": 0.2}],
                         n_lumps=6, n_free=6, settle_time=0.15, wall_material="steel",
                         gravity=(0, 0, -9.81), drop_height=0.012)
    res = run(params, tmp_path)
    assert res["members_per_lump"] == [5] * 6
    assert res["bonds"] >= 6 * 4                            # each lump at least spanning
    assert res["intact_bonds"] == res["bonds"]              # a gentle pour keeps them whole
    assert res["cluster_sizes"] == [5] * 6 + [1] * 6
    assert res["bonds_across_lumps"] == 0
    assert res["phys_between_lumps"] == ["MindlinPhys"]     # lumps meet the floor/each other as calibrated
    assert [row[3] for row in res["lump_count_rule"]] == [4, 18, 53]   # round(0.2 n / 5)


# --- particle_shape -----------------------------------------------------------------------------
def test_elongated_templates_keep_volume_and_have_the_aspect_ratio(tmp_path):
    params = mech_params("clump_shape", [{"name": "particle_shape", "aspect_ratio": {"RRS": 2.0, "RHB": 3.0}}],
                         discretization=20)
    res = run(params, tmp_path)["materials"]
    assert res["RRS"]["members"] == 3 and res["RHB"]["members"] == 4
    for name in ("RRS", "RHB"):
        # YADE's own clump mass (grid discretization 20) against the template's exact volume
        assert res[name]["yade_volume_m3"] == pytest.approx(res[name]["target_volume_m3"], rel=0.02)
        assert res[name]["aspect_ratio_measured"] == pytest.approx(res[name]["aspect_ratio_set"], rel=1e-9)
    # RRS: the sphere of mean volume of radii uniform in [2, 3] mm
    assert res["RRS"]["target_volume_m3"] == pytest.approx(math.pi / 3 * (3e-3 ** 4 - 2e-3 ** 4) / 1e-3, rel=1e-9)


# --- cost ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("mechanism", [{"name": "capillary_bridges"},
                                       {"name": "consolidation_adhesion"},
                                       {"name": "hold_relaxation"}])
def test_cost_probe_times_the_mechanism_on_every_contact(mechanism, tmp_path):
    """The cost probe behind docs/mechanisms.md's figures measures what it says: all 300 pairs in
    contact, both variants timed. The figures themselves come from benchmarks/mechanism_cost.py
    (timings are benchmarks, not pass/fail limits)."""
    params = mech_params("cost", [mechanism], n_pairs=300, steps=100, tested=[mechanism["name"]])
    res = run(params, tmp_path)
    assert res["contacts"] == 300
    assert res["s_per_step_base"] > 0 and res["s_per_step_with"] > 0
