"""The candidate mechanisms acting in the real repose and mat tests (real YADE, `tiny`, seed 1).

Three runs, one after the other (~1-1.5 min each on one core): a repose run with `agglomerates`
(config/mechanisms/agglomerates.yaml), and the mat test of the same seed without and with
`hold_relaxation` (config/mechanisms/hold_relaxation.yaml), both at the schema defaults.
"""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import pytest

from demcal.config import load_config
from demcal.paths import ROOT
from demcal.sim.bending_cli import run_bending
from demcal.sim.repose_cli import run_repose
from yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, requires_yade]

PROFILE, SEED = "tiny", 1
# the measured decay may miss the law's prediction by this much (absolute): the ram holds
# position, but the packing moves a little while its contacts soften (measured at seeds 1, 2:
# 1.0-1.1 points below the law)
DECAY_TOLERANCE = 0.02


def hold_decay(compression_csv):
    """(F at hold start - F at hold end) / F at hold start over the rows of phase 'hold', and
    the rows' (time, force)."""
    with open(compression_csv) as fh:
        rows = [(float(r["time_s"]), float(r["force_N"])) for r in csv.DictReader(fh) if r["phase"] == "hold"]
    return (rows[0][1] - rows[-1][1]) / rows[0][1], rows


def predicted_decay(base_decay, facts, t_first, t_last, t_start):
    """The decay the relaxation law predicts on top of the run without it: every contact's force
    x (1 - alpha (1 - exp(-t/tau))) at the lab clock t = clock_scale (t_sim - hold start)."""
    def kept(t_sim):
        t = facts["clock_scale"] * (t_sim - t_start)
        return 1 - facts["alpha"] * (1 - math.exp(-t / facts["tau_lab_s"]))
    return 1 - (1 - base_decay) * kept(t_last) / kept(t_first)


@pytest.fixture(scope="module")
def repose_with_lumps(tmp_path_factory):
    cfg = load_config(ROOT / "config/mechanisms/agglomerates.yaml")
    return run_repose(cfg, PROFILE, SEED, {}, tmp_path_factory.mktemp("repose_lumps"))


@pytest.fixture(scope="module")
def mats(tmp_path_factory):
    root = tmp_path_factory.mktemp("mats")
    out = {}
    for name, cfg in (("base", load_config()),
                      ("relax", load_config(ROOT / "config/mechanisms/hold_relaxation.yaml"))):
        run_bending(cfg, PROFILE, SEED, {}, root / name)
        out[name] = (json.loads((root / name / "yade" / "result.json").read_text()), root / name)
    return out


def test_repose_with_agglomerates_builds_the_stated_lumps_and_measures_an_angle(repose_with_lumps):
    res = repose_with_lumps
    ag = res["simulation"]["agglomerates"]
    counts = res["simulation"]["counts"]          # the mix before lumping
    assert ag["lumps_built"] == round(0.1 * counts["RRS"] / 4) > 0   # schema defaults: 10 %, lumps of 4
    assert ag["lump_members"] == 4 * ag["lumps_built"]
    assert ag["fill_counts"]["RRS"] == counts["RRS"] - ag["lump_members"]
    assert ag["bonds"] >= 3 * ag["lumps_built"]   # a spanning tree per lump at least
    assert ag["bonds_intact"] + ag["bonds_broken"] == ag["bonds"]
    assert res["n_particles"] == sum(counts.values())   # the lump members are particles too
    assert 0 < res["angle_deg"] < 90
    print(f"agglomerates seed {SEED}: {ag['lumps_built']} lumps, {ag['bonds']} bonds, "
          f"{ag['bonds_intact']} intact at the end; angle {res['angle_deg']:.2f} deg")


def test_hold_relaxation_decays_the_held_force_by_the_law(mats):
    (base, base_dir), (relax, relax_dir) = mats["base"], mats["relax"]
    d0, _ = hold_decay(base_dir / "compression.csv")
    d1, rows = hold_decay(relax_dir / "compression.csv")
    facts = relax["hold_relaxation"]
    assert facts["clock_at_hold_end_s"] == pytest.approx(facts["lab_hold_time_s"], rel=1e-3)
    assert "hold_relaxation" not in base
    # the press is the same run until the hold starts (the clock stands still before it)
    assert relax["compression_time_s"] == base["compression_time_s"]
    expect = predicted_decay(d0, facts, rows[0][0], rows[-1][0], facts["hold_start_time_s"])
    print(f"hold decay without {d0:.4f}, with {d1:.4f}, law {expect:.4f}; bending peak "
          f"{base['bending_strength_Pa']:.0f} -> {relax['bending_strength_Pa']:.0f} Pa")
    assert d1 > d0 + 0.1
    assert d1 == pytest.approx(expect, abs=DECAY_TOLERANCE)
