"""Signature arithmetic (paired seeds, z, per-unit effect) and its cache, without YADE: the
simulation is replaced by synthetic bending run folders written with the real run parameters."""
from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from demcal.config import load_config
from demcal.diagnose import signatures as S
from demcal.diagnose import simulate
from tests.diagnose.run_folders import write_bending_run

LEVELS = {"X6": 0.044, "X9": 0.54}


def test_paired_effect_cancels_the_packing():
    # seeds scatter by 10 units; the mechanism adds 2 to every seed: the pair cancels the scatter
    off = np.array([0.0, 10.0, 20.0])
    r = S.effect(off, off + 2.0, d_param=0.5)
    assert r["difference"] == pytest.approx(2.0)
    assert r["se"] == pytest.approx(0.0)
    assert r["noise"] == pytest.approx(10.0)
    assert r["z"] == pytest.approx(0.2)  # against one run's scatter: small
    assert r["t"] == np.inf  # the paired test: exact
    assert r["per_unit"] == pytest.approx(4.0)


def test_effect_standard_error_and_direction():
    off = np.array([1.0, 2.0, 3.0])
    on = off + np.array([3.0, 4.0, 5.0])
    r = S.effect(off, on, d_param=2.0)
    assert r["difference"] == pytest.approx(4.0)
    assert r["se"] == pytest.approx(1.0 / np.sqrt(3))
    assert r["z"] == pytest.approx(4.0)  # sd of off = 1
    assert r["per_unit"] == pytest.approx(2.0)
    assert S.direction(r, "stiffer", "softer") == "stiffer"
    r2 = S.effect(off, off - 0.5 + np.array([0, 0.1, -0.1]), 1.0)
    assert S.direction(r2, "stiffer", "softer") == "softer, within seed noise"


def test_effect_needs_paired_seeds():
    with pytest.raises(ValueError, match="paired seeds"):
        S.effect([1.0, 2.0], [1.0, 2.0, 3.0], 1.0)
    with pytest.raises(ValueError, match="paired seeds"):
        S.effect([1.0], [2.0], 1.0)


def test_settings_inside_the_documented_ranges():
    import yaml
    from demcal.paths import SCHEMA
    defs = yaml.safe_load(open(SCHEMA))["$defs"]
    cfg = load_config("config/config.yaml")
    for name, st in S.SETTINGS.items():
        props = defs[f"mechanism_{name}"]["properties"]
        for k, v in st.entry.items():
            rng = props[k].get("x-range") if k != "name" else None
            for val in (v.values() if isinstance(v, dict) else [v]):
                if rng:
                    assert rng[0] <= val <= rng[1], (name, k, val, rng)
        mc = S.mechanism_config(cfg, st.entry)  # the schema accepts it
        assert mc["contact"]["mechanisms"][-1]["name"] == name
        assert S.key("repose", mc, "tiny", LEVELS, st.entry) != S.key("repose", cfg, "tiny", LEVELS, None)


def _fake_simulation(calls):
    """A stand-in for run_bending: synthetic curves, stress x 0.8 when hold_relaxation is listed."""
    def run(cfg, profile, seed, levels, folder):
        calls.append((seed, folder))
        write_bending_run(folder, seed=seed)
        on = any((m if isinstance(m, str) else m["name"]) == "hold_relaxation" for m in cfg["contact"]["mechanisms"])
        if on:
            b = pd.read_csv(folder / "bending.csv")
            b["stress_Pa"] *= 0.8
            b.to_csv(folder / "bending.csv", index=False)
        res = json.loads((folder / "result.json").read_text())
        res["parameters"] = json.loads(json.dumps(simulate._params("bending", cfg, profile, seed, levels)))
        (folder / "result.json").write_text(json.dumps(res))
    return lambda kind: run


def test_signature_cached_second_call_runs_nothing(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(simulate, "_simulate", _fake_simulation(calls))
    cfg = load_config("config/config.yaml")
    seeds = [101, 102, 103]
    rows = S.measure("hold_relaxation", cfg, "tiny", LEVELS, seeds, tmp_path, log=lambda m: None)
    assert len(calls) == 6  # 3 seeds x (off, on)
    peak = next(r for r in rows if r["segment"] == "peak")
    # same seed, same synthetic curve: each pair differs by exactly -20 % of its peak
    assert peak["difference"] == pytest.approx(-0.2 * peak["off_mean"])
    assert peak["on_mean"] == pytest.approx(0.8 * peak["off_mean"])
    assert peak["per_unit"] == pytest.approx(peak["difference"] / 0.3)
    assert peak["direction"].startswith("lower")
    stiff = next(r for r in rows if r["segment"] == "loading slope")
    assert stiff["difference"] == pytest.approx(0.0, abs=1e-9)  # the compression curve was not touched
    assert S.signature_file(tmp_path, "hold_relaxation", "bending", cfg, "tiny", LEVELS, seeds).is_file()

    calls.clear()
    again = S.measure("hold_relaxation", cfg, "tiny", LEVELS, seeds, tmp_path, log=lambda m: None)
    assert calls == [] and again == json.loads(json.dumps(rows))


def test_cache_keyed_by_setting_seeds_and_levels(tmp_path):
    cfg = load_config("config/config.yaml")
    f = S.signature_file(tmp_path, "hold_relaxation", "bending", cfg, "tiny", LEVELS, [101, 102])
    assert f != S.signature_file(tmp_path, "hold_relaxation", "bending", cfg, "tiny", LEVELS, [101, 102, 103])
    assert f != S.signature_file(tmp_path, "hold_relaxation", "bending", cfg, "tiny", {"X6": 0.05}, [101, 102])
    assert f != S.signature_file(tmp_path, "hold_relaxation", "bending", cfg, "quick", LEVELS, [101, 102])


def test_no_simulate_leaves_missing_runs_out(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(simulate, "_simulate", _fake_simulation(calls))
    cfg = load_config("config/config.yaml")
    assert S.measure("compaction_bonds", cfg, "tiny", LEVELS, [101, 102], tmp_path, simulate=False,
                     log=lambda m: None) == []
    assert calls == []


def test_a_seed_without_a_value_is_said_so():
    r = S.effect([1.0, 2.0, 3.0], [1.5, np.nan, 3.5], 1.0)
    assert np.isnan(r["difference"]) and np.isnan(r["z"]) and np.isnan(r["t"])
    assert S.direction(r, "up", "down") == "not measured (a seed has no value)"


def test_float_rounding_is_no_effect():
    off = np.array([2.2e-5, 2.2e-5, 2.2e-5])
    r = S.effect(off, off + np.array([0.0, 0.0, 1.4e-17]), 1.0)
    assert r["difference"] == 0.0 and r["z"] == 0.0


def test_expected_directions_are_checked_against_the_measured_rows():
    from demcal.diagnose.signatures import EXPECTED, SETTINGS, expectation_rows
    assert set(EXPECTED) == set(SETTINGS)  # every mechanism documents at least one direction
    rows = [{"mechanism": "hold_relaxation", "test": "compression", "segment": "force decay during the hold",
             "difference": 0.2, "z": 5.0},
            {"mechanism": "hold_relaxation", "test": "bending", "segment": "peak", "difference": 300.0, "z": 0.5}]
    got = {(r["test"], r["segment"]): r["verdict"] for r in expectation_rows(rows)}
    assert got == {("compression", "force decay during the hold"): "agrees, beyond noise",
                   ("bending", "peak"): "opposite, within noise"}
    assert expectation_rows([{**rows[0], "mechanism": "compaction_bonds"}])[0]["verdict"] == "not measured"
