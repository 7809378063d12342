"""demcal twin without YADE: the strength -> setting mapping against the schema, the concealment
loop on a known response, a whole twin on a fake simulator (its folder loads and names nothing of
the truth), and the refusals of bad input before any simulation."""
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from demcal.cli import main
from demcal.config import load_config
from demcal.diagnose import twin_setting as ts
from demcal.diagnose.conceal import secant_conceal
from demcal.diagnose.twin import TwinOptions, make_twin, twin_seeds
from demcal.errors import UserError
from demcal.paths import DEFAULT_CONFIG, SCHEMA
from demcal.recordings.load import load_recordings
from tests.diagnose import twin_fakes

LEVELS = "docs/measurements/2026-12-16-locate/levels.json"
SCHEMA_DEFS = yaml.safe_load(SCHEMA.read_text())["$defs"]
# the main parameter each mechanism's strength moves (docs/diagnosis.md, the twins' table)
EXPECTED = {"capillary_bridges": "mobile_liquid_share", "consolidation_adhesion": "growth",
            "compaction_bonds": "strength_scale", "hold_relaxation": "alpha", "particle_shape": "aspect_ratio",
            "agglomerates": "lump_fraction"}


@pytest.fixture(scope="module")
def cfg():
    return load_config(DEFAULT_CONFIG)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_strength_maps_off_to_top_of_the_documented_range(cfg, name):
    prop = SCHEMA_DEFS[f"mechanism_{name}"]["properties"][EXPECTED[name]]
    lo, hi = prop["x-range"]
    off = ts.MAIN[name].off
    assert ts.MAIN[name].parameter == EXPECTED[name]
    assert lo <= off <= hi or (off == 0 and lo > 0)  # the off end: the range's low end, or below it (no liquid)
    assert ts.mechanism_entry(name, 0.0, cfg) is None  # S = 0: the baseline, not listed
    for s, want in ((0.5, off + 0.5 * (hi - off)), (1.0, hi)):
        entry = ts.mechanism_entry(name, s, cfg)
        value = entry[EXPECTED[name]]
        if name == "particle_shape":
            assert set(value) == {"RRS"}  # every sphere material of the study; RHB keeps its husk
            value = value["RRS"]
        assert value == pytest.approx(want)
        merged = ts.merged_config(cfg, ts.overlay(DEFAULT_CONFIG, cfg, entry))  # the schema accepts it
        listed = [m for m in merged["contact"]["mechanisms"] if isinstance(m, dict) and m["name"] == name]
        assert len(listed) == 1 and merged["contact"]["mechanisms"][:3] == cfg["contact"]["mechanisms"][:3]


def test_overlay_file_loads_as_a_config(cfg, tmp_path):
    entry = ts.mechanism_entry("hold_relaxation", 0.5, cfg)
    path = ts.write_overlay(tmp_path / "o.yaml", ts.overlay(DEFAULT_CONFIG, cfg, entry, 0.05), "test")
    loaded = load_config(path)
    assert yaml.safe_load(path.read_text())["extends"] == "config/config.yaml"  # portable: from the repository root
    assert loaded["bending_test"]["bonds"]["force_factor"] == 0.05
    assert {"name": "hold_relaxation", "alpha": 0.3} in [
        {k: m[k] for k in ("name", "alpha")} for m in loaded["contact"]["mechanisms"] if isinstance(m, dict)]


def linear(slope, x_star, noise_se, rng):
    calls = []

    def measure(x):
        calls.append(x)
        return slope * (x - x_star) + rng.normal(0, noise_se), noise_se
    return measure, calls


def test_conceal_converges_on_a_linear_response():
    rng = np.random.default_rng(0)
    measure, calls = linear(40.0, 0.42, 0.05, rng)  # the prior slope (30) is off by a third
    res = secant_conceal("X9", measure, 0.544, prior_slope=30.0, bounds=(0.1, 0.7), floor=0.2, max_steps=4)
    assert res.converged and res.reason == "within the seed noise"
    assert res.x == pytest.approx(0.42, abs=0.2 / 40 + 3 * 0.05 / 40)
    assert 2 <= len(calls) <= 4  # the calibrated value, then one or two secant steps
    assert abs(res.final.gap) <= res.final.tolerance


def test_conceal_stops_within_noise_at_the_start_without_a_step():
    measure, calls = linear(40.0, 0.544, 0.0, np.random.default_rng(1))
    res = secant_conceal("X9", measure, 0.544, prior_slope=30.0, bounds=(0.1, 0.7), floor=0.5, max_steps=4)
    assert res.converged and res.x == 0.544 and len(calls) == 1


def test_conceal_stops_after_max_steps_and_keeps_the_best():
    # a gap that no value closes (a mechanism the parameter cannot offset): 1.5-2.5 everywhere
    def measure(x):
        return 2.0 + 0.5 * math.sin(20 * x), 0.1
    res = secant_conceal("X9", measure, 0.544, prior_slope=30.0, bounds=(-5.0, 5.0), floor=0.2, max_steps=3)
    assert not res.converged and len(res.steps) == 4 and "after 3" in res.reason
    assert res.x == min(res.steps, key=lambda s: abs(s.gap)).x


def test_conceal_stops_at_a_bound():
    res = secant_conceal("X9", lambda x: (40 * (x - 0.0), 0.1), 0.5, prior_slope=30.0, bounds=(0.1, 0.7),
                         floor=0.2, max_steps=6)
    assert not res.converged and "bound 0.1" in res.reason and res.x == pytest.approx(0.1)


def test_seed_blocks_are_apart_from_the_calibration_and_the_diagnosis():
    a, b = twin_seeds(0, 5, 3, 2), twin_seeds(999, 30, 30, 30)
    for blocks in (a, b):
        every = [s for v in blocks.values() for s in v]
        assert len(set(every)) == len(every) and min(every) >= 20000
    assert not set(twin_seeds(1, 30, 30, 30)["piles"]) & set(twin_seeds(2, 30, 30, 30)["piles"])


def options(tmp_path, **kw):
    base = dict(config=None, profile="tiny", mechanism="capillary_bridges", strength=0.5, seed=3,
                out=tmp_path / "rec", truth=tmp_path / "truth" / "t.json", levels=Path(LEVELS))
    return TwinOptions(**{**base, **kw})


def test_twin_on_a_fake_simulator_loads_conceals_and_hides_the_truth(tmp_path):
    twin_fakes.CALLS.clear()
    o = options(tmp_path)
    truth = make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    rec = load_recordings(o.out)
    assert len(rec.photos) == 5 and len(rec.angle_deg.repeats) == 5
    assert len(rec.compression_curves) == 3 and len(rec.bending_curves) == 3 and rec.bending_strength_Pa.n == 3
    assert all(p.scale_from == "mm_per_px" and abs(p.profile.tilt_deg) > 0.5 for p in rec.photos)  # tilted, levelled
    # the known response: +5 deg at S = 0.5 is taken back by X9 falling 5/40 = 0.125
    ang = truth["concealment"]["angle"]
    assert ang["converged"] and truth["retuned"]["X9"]["to"] == pytest.approx(0.544 - 0.125, abs=0.03)
    peak = truth["concealment"]["peak"]
    assert peak["converged"] and truth["retuned"]["bending_test.bonds.force_factor"]["to"] == pytest.approx(
        0.033 / 1.15, rel=0.05)
    assert truth["entry"] == {"name": "capillary_bridges", "mobile_liquid_share": pytest.approx(0.15)}
    assert set(truth["seeds"]["piles"]).isdisjoint(range(1, 20000))
    # the recorded headline matches the baseline within its noise
    for name in ("angle", "peak"):
        hw = truth["recorded_vs_baseline"][name]
        assert abs(hw["difference"]) < 3 * hw["se"]
    # nothing in DIR names the truth
    for f in Path(o.out).iterdir():
        text = f.read_bytes().lower()
        words = [n.encode() for n in ts.NAMES if n != "none"] + [b"mobile_liquid", b"mechanism", b"truth"]
        if f.suffix != ".jpg":  # short words turn up by chance in compressed image bytes
            words += [b"x9", b"force_factor", b"twin_work", b"strength_scale"]
        for word in words:
            assert word not in text, (f.name, word)
    assert Path(o.truth).is_file() and not Path(o.truth).is_relative_to(o.out)
    assert (Path(o.truth).parent / "t_work" / "overlay.yaml").is_file()
    # the diagnosis reads it: demcal locate against the baseline's concealment runs
    baseline = sorted(str(f) for f in (Path(o.truth).parent / "t_work" / "runs").glob("baseline-*/*/seed_*"))
    assert len(baseline) == 4
    assert main(["locate", "--recordings", str(o.out), "--out", str(tmp_path / "loc"), "--runs", *baseline]) == 0
    segments = {(r["test"], r["segment"]) for r in json.loads((tmp_path / "loc" / "located.json").read_text())["rows"]}
    assert {("pile", "crest"), ("compression", "force decay during the hold"), ("bending", "peak")} <= segments
    n_runs = len(twin_fakes.CALLS)
    make_twin(o, simulate=twin_fakes.no_simulation, log=lambda m: None)  # a rerun: every run cached
    assert len(twin_fakes.CALLS) == n_runs
    assert json.loads(Path(o.truth).read_text())["retuned"] == truth["retuned"]


def test_null_twin_runs_the_baseline_and_nothing_else(tmp_path):
    twin_fakes.CALLS.clear()
    o = options(tmp_path, mechanism="none", strength=0.0, piles=2, bending=False)
    truth = make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    assert truth["entry"] is None and truth["concealment"] == {"done": False, "why": "the baseline model: nothing to conceal"}
    assert twin_fakes.CALLS == [("repose", s) for s in truth["seeds"]["piles"]]
    assert len(load_recordings(o.out).photos) == 2


@pytest.mark.parametrize("change,option", [
    ({"mechanism": "wet_straw"}, "--mechanism"),
    ({"strength": 1.5}, "--strength"),
    ({"strength": -0.1}, "--strength"),
    ({"strength": float("nan")}, "--strength"),
    ({"mechanism": "none", "strength": 0.4}, "--strength"),
    ({"levels": None}, "--levels"),
    ({"levels": Path("no/such/levels.json")}, "--levels"),
    ({"piles": 1}, "--piles"),
    ({"seed": -1}, "--seed"),
])
def test_bad_input_refused_before_any_simulation(tmp_path, change, option):
    with pytest.raises(UserError, match=option):
        make_twin(options(tmp_path, **change), simulate=twin_fakes.no_simulation, log=lambda m: None)
    assert not (tmp_path / "rec").exists()


def test_truth_inside_out_refused(tmp_path):
    with pytest.raises(UserError, match="--truth"):
        make_twin(options(tmp_path, truth=tmp_path / "rec" / "t.json"), simulate=twin_fakes.no_simulation)


def test_cli_refusal_names_the_option(tmp_path, capsys):
    argv = ["twin", "--profile", "tiny", "--mechanism", "capillary_bridges", "--strength", "2", "--seed", "1",
            "--levels", LEVELS, "--out", str(tmp_path / "rec"), "--truth", str(tmp_path / "t.json")]
    assert main(argv) == 2
    assert "--strength 2.0" in capsys.readouterr().err
    argv[argv.index("capillary_bridges")] = "nonsense"
    assert main(argv) == 2
    assert "--mechanism 'nonsense'" in capsys.readouterr().err


def test_a_mechanism_that_cannot_act_on_the_pile_leaves_the_angle_unconcealed(tmp_path):
    """hold_relaxation has no hold to act on in the repose test: its paired piles differ only by the
    pour's chaos, which a secant on 2 seeds would chase to a bound; X9 stays calibrated."""
    o = options(tmp_path, mechanism="hold_relaxation", strength=0.5, piles=2, mats=2)
    truth = make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    assert truth["concealment"]["angle"]["done"] is False and "repose" in truth["concealment"]["angle"]["why"]
    assert truth["retuned"]["X9"]["to"] == truth["retuned"]["X9"]["from"]
    assert truth["concealment"]["peak"]["converged"]  # the peak is still concealed


def test_out_of_library_wall_friction_changes_only_the_wall_pairs(cfg, tmp_path):
    assert ts.mechanism_entry("wall_friction", 1.0, cfg) is None  # not a mechanism of the library
    pairs = ts.outside_pairs("wall_friction", 0.5, cfg)
    assert set(pairs) == {"RHB-steel", "RRS-steel"}
    assert pairs["RRS-steel"]["static_friction"] == pytest.approx(0.4 + 0.5 * ts.WALL_FRICTION_SPAN)
    merged = ts.merged_config(cfg, ts.overlay(DEFAULT_CONFIG, cfg, None, pairs=pairs))
    assert merged["contact"]["pairs"]["RRS-steel"]["rolling_friction"] == cfg["contact"]["pairs"]["RRS-steel"]["rolling_friction"]
    assert merged["contact"]["pairs"]["RRS-RRS"] == cfg["contact"]["pairs"]["RRS-RRS"]
    path = ts.write_overlay(tmp_path / "o.yaml", ts.overlay(DEFAULT_CONFIG, cfg, None, pairs=pairs), "test")
    assert load_config(path)["contact"]["pairs"]["RHB-steel"]["static_friction"] == pytest.approx(0.6)
    o = options(tmp_path, mechanism="wall_friction", strength=0.5, piles=2, mats=2)
    truth = make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    assert truth["outside_library"] and truth["pairs_changed"] == pairs and truth["main_parameter"] is None


def test_mats_only_twin_records_no_pile(tmp_path):
    twin_fakes.CALLS.clear()
    o = options(tmp_path, mechanism="hold_relaxation", strength=0.5, piles=0, mats=2)
    truth = make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    rec = load_recordings(o.out)
    assert not rec.photos and rec.angle_deg is None and len(rec.bending_curves) == 2
    assert {k for k, _ in twin_fakes.CALLS} == {"bending"} and "angle_deg" not in truth["recorded"]
    with pytest.raises(UserError, match="--piles 0"):
        make_twin(options(tmp_path, piles=0, bending=False), simulate=twin_fakes.no_simulation)


def test_out_of_library_wall_adhesion_raises_only_the_wall_pairs_surface_energy(cfg):
    assert ts.mechanism_entry("wall_adhesion", 0.8, cfg) is None
    pairs = ts.outside_pairs("wall_adhesion", 0.8, cfg)
    assert set(pairs) == {"RHB-steel", "RRS-steel"}
    for p in pairs:
        assert set(pairs[p]) == {"surface_energy"}
        assert pairs[p]["surface_energy"] == pytest.approx(cfg["contact"]["pairs"][p]["surface_energy"] + 0.8)


def test_a_pile_the_camera_cannot_measure_is_repeated_with_the_next_seed(tmp_path):
    """As the wall-adhesion twin (2026-12-21): one recorded pile stands as a shell with no
    descending flank. It is repeated with the next seed (a lab repeats a failed test); the
    recordings get 5 measurable photos and a note, the truth says which pile was repeated."""
    o = options(tmp_path, mechanism="none", strength=0.0)
    bad = twin_seeds(o.seed, 5, 3, 2)["piles"][1]

    def funnel_repose(cfg, profile, seed, levels, folder):
        twin_fakes.fake_repose(cfg, profile, seed, levels, folder)
        if seed == bad:  # upside down: wide at the top, a flank rising outward
            p = Path(folder) / "yade" / "particles.csv"
            df = pd.read_csv(p)
            df["z"] = df["z"].max() - df["z"] + df["radius"]
            df.to_csv(p, index=False)

    truth = make_twin(o, simulate=lambda k: funnel_repose if k == "repose" else twin_fakes.fake_bending,
                      log=lambda m: None)
    rec = load_recordings(o.out)
    assert len(rec.photos) == 5
    assert [Path(r["run"]).name for r in truth["piles_repeated"]] == [f"seed_{bad}"]
    assert f"seed_{bad}" not in " ".join(truth["runs"]["piles"])
    assert "repeated" in yaml.safe_load((Path(o.out) / "recordings.yaml").read_text())["notes"]

