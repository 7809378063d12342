"""demcal diagnose without YADE, on the twins' fake simulator (tests/diagnose/twin_fakes.py: the
pile angle rises 10 deg and the bending peak 30 % per unit strength of any mechanism; a repose-only
mechanism such as hold_relaxation's signature is 0 on the pile by construction):
the stages run in order, what is located is what the twin hid, the mechanism acting on both tests
is named over one acting on the mat only, the refit re-simulates and at least halves the flagged
misfit, the cache makes a second diagnosis pay only for nothing, and bad input is refused before
any simulation. The identification on real physics is the YADE test's and the benchmark's job."""
import json
from pathlib import Path

import numpy as np
import pytest

from demcal.cli import main
from demcal.diagnose import evidence as ev
from demcal.diagnose.diagnosis import Options, diagnose, entry_at
from demcal.diagnose.twin import TwinOptions, make_twin
from demcal.errors import UserError
from tests.diagnose import twin_fakes

LEVELS = Path("docs/measurements/2026-12-16-locate/levels.json")
FIELDS = {"mismatch", "located", "mechanism", "candidates", "fit_before", "fit_after", "held_out", "summary"}


def twin(tmp_path, mechanism, strength, **kw):
    o = TwinOptions(config=None, profile="tiny", mechanism=mechanism, strength=strength, seed=4,
                    out=tmp_path / f"rec_{mechanism}", truth=tmp_path / "truth" / f"{mechanism}.json", levels=LEVELS,
                    conceal=False, piles=5, mats=3, **kw)
    make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    return o.out


def options(tmp_path, rec, **kw):
    base = dict(recordings=rec, out=tmp_path / "diag", levels=LEVELS, profile="tiny", seeds=3, jobs=2,
                cache=tmp_path / "cache", mechanisms=["agglomerates", "hold_relaxation"], parameters=["X6", "force_factor"])
    return Options(**{**base, **kw})


@pytest.fixture(scope="module")
def agglomerated(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("diag")
    rec = twin(tmp, "agglomerates", 1.0)
    twin_fakes.CALLS.clear()
    logs = []
    result = diagnose(options(tmp, rec), simulate=twin_fakes.fake_simulate, log=logs.append)
    return tmp, rec, result, logs, list(twin_fakes.CALLS)


def test_hidden_mechanism_is_located_named_refitted_and_the_flagged_misfit_halved(agglomerated):
    tmp, _, result, logs, _ = agglomerated
    assert FIELDS <= set(result)
    assert result["mismatch"] and result["verdict"] == "named" and result["mechanism"] == "agglomerates"
    assert "pile" in {r["test"] for r in result["located"]}  # the fake's 10 deg steeper cones
    top = result["candidates"][0]
    assert top["name"] == "agglomerates" and top["accepted"]
    # the fake's truth: S = 1 (10 deg, +30 %); the linear refit from a secant at the signature's lump_fraction
    s = top["parameters"]["strength"]
    assert s["interval_95"][0] <= 1.0 + 1e-9 and s["value"] > 0.6
    assert result["fit_after"]["mechanism"] == "agglomerates"
    assert result["fit_after"]["flagged"] <= 0.5 * result["fit_before"]["flagged"] and result["confirmed"]
    assert result["held_out"]["test"] in ("pile", "compression", "bending") and result["held_out"]["passed"]
    # the mat-only candidate cannot explain the pile: not accepted, or (nothing flagged in the mat)
    # not even measured, with the reason
    other = [c for c in result["candidates"] if c["name"] == "hold_relaxation"]
    assert (other and not other[0]["accepted"]) or "hold_relaxation" in result["not_measured"]
    assert "agglomerates" in result["summary"] and "misfit in the flagged segments" in result["summary"]
    on_disk = json.loads((tmp / "diag" / "diagnosis.json").read_text())
    assert on_disk["mechanism"] == "agglomerates"
    for f in [*on_disk["figures"]["before"], *on_disk["figures"]["after"], on_disk["figures"]["misfit"]]:
        assert (tmp / "diag" / f).is_file(), f
    stages = [int(m.split()[1][0]) for m in logs if m.startswith("stage ")]
    assert stages == sorted(stages) and set(stages) == {1, 2, 3, 4, 5}  # every stage, in order
    assert any("runs left" in m or "not yet done" in m for m in logs)  # progress while it runs


def test_a_second_diagnosis_of_the_same_calibration_simulates_nothing(agglomerated, tmp_path):
    tmp, rec, first, _, _ = agglomerated
    twin_fakes.CALLS.clear()
    again = diagnose(options(tmp, rec, out=tmp_path / "again"), simulate=twin_fakes.no_simulation, log=lambda m: None)
    assert again["runs"]["simulated"] == 0 and not twin_fakes.CALLS
    assert again["mechanism"] == first["mechanism"]
    assert again["fit_after"]["flagged"] == pytest.approx(first["fit_after"]["flagged"])  # same seeds, same numbers
    only = diagnose(options(tmp, rec, out=tmp_path / "only", cached_only=True), simulate=twin_fakes.no_simulation,
                    log=lambda m: None)
    assert (only["verdict"], only["mechanism"]) == (again["verdict"], again["mechanism"])


def test_cached_only_refuses_a_missing_run_before_simulating_it(agglomerated, tmp_path):
    _, rec, _, _, _ = agglomerated
    twin_fakes.CALLS.clear()
    with pytest.raises(UserError, match="--cached-only: .* not in the cache"):
        diagnose(options(tmp_path, rec, cache=tmp_path / "empty", cached_only=True), simulate=twin_fakes.fake_simulate,
                 log=lambda m: None)
    assert not twin_fakes.CALLS and not (tmp_path / "diag" / "diagnosis.json").exists()


def test_baseline_recordings_give_no_mismatch_and_no_more_runs(tmp_path):
    rec = twin(tmp_path, "none", 0.0)
    twin_fakes.CALLS.clear()
    result = diagnose(options(tmp_path, rec, seeds=4), simulate=twin_fakes.fake_simulate, log=lambda m: None)
    assert not result["mismatch"] and result["mechanism"] is None and result["fit_after"] is None
    assert result["verdict"] == "no structural mismatch" and "No structural mismatch" in result["summary"]
    assert len(twin_fakes.CALLS) == 8  # the baseline's 4 seeds of each test, nothing else


@pytest.mark.parametrize("change,word", [
    ({"levels": None}, "--levels"),
    ({"seeds": 1}, "--seeds"),
    ({"mechanisms": ["wet_straw"]}, "--mechanisms"),
    ({"parameters": ["X99"]}, "--parameters X99"),
    ({"recordings": Path("no/such/folder")}, "no/such/folder"),
    ({"profile": "huge"}, "huge"),
])
def test_bad_input_refused_before_any_simulation(tmp_path, change, word):
    rec = tmp_path / "rec"
    if "recordings" not in change:
        rec = twin(tmp_path, "none", 0.0, bending=False)
    with pytest.raises(UserError, match=word.replace("/", ".")):
        diagnose(options(tmp_path, rec, **change), simulate=twin_fakes.no_simulation, log=lambda m: None)


def test_cli_refusal_names_the_option(tmp_path, capsys):
    assert main(["diagnose", "--recordings", "recordings/paper", "--out", str(tmp_path / "d"), "--seeds", "1",
                 "--levels", str(LEVELS)]) == 2
    assert "--seeds 1" in capsys.readouterr().err


def test_evidence_table_lines_up_and_leaves_out_what_cannot_be_weighed():
    rows = [
        {"test": "pile", "segment": "crest", "test_kind": "standardised residual", "difference": 2.0, "se": 1.0,
         "flagged": True},
        {"test": "pile", "segment": "crest", "test_kind": "runs test", "flagged": False},
        {"test": "bending", "segment": "strength", "test_kind": "standardised residual", "difference": -1.0,
         "se": 0.5, "flagged": False},
        {"test": "compression", "segment": "springback", "test_kind": "standardised residual", "difference": 0.1,
         "se": 0.0, "flagged": False},
    ]
    t = ev.table(rows)
    assert t.keys == [("pile", "crest"), ("bending", "strength")] and t.flagged.tolist() == [True, False]
    assert len(t.left_out) == 1 and "springback" in t.left_out[0]
    sig, missing = ev.line_up(t, [{"test": "bending", "segment": "peak", "per_unit": 3.0},
                                  {"test": "pile", "segment": "crest", "per_unit": float("nan")}], "per_unit", 2.0)
    assert sig.tolist() == [0.0, 6.0] and missing == ["pile: crest"]  # strength is the curve's peak
    assert ev.held_out_test(t) == "bending"  # the test with fewer flagged segments
    m = ev.misfit(rows, [("pile", "crest")])
    assert m["flagged"] == pytest.approx(4.0) and m["overall"] == pytest.approx(8.0)


def test_refit_entry_scales_the_signature_setting():
    e = entry_at("agglomerates", 0.5)
    assert e["lump_fraction"] == pytest.approx(0.5 * 0.5) or 0 < e["lump_fraction"] < 1
    assert e["bond_strength"] == 0.1  # the signature's own other settings kept
    assert entry_at("particle_shape", 1.0)["aspect_ratio"]["RRS"] > 2.0 and entry_at("hold_relaxation", 0.0) is None
    assert np.isfinite(entry_at("hold_relaxation", 1.0)["alpha"])


@pytest.mark.parametrize("mechanism,strength", [("agglomerates", 1.0), ("none", 0.0)])
def test_recordings_corrupted_as_real_ones_give_the_same_answer(tmp_path, mechanism, strength):
    """The same twin runs recorded by ideal instruments (PNG, no load noise) and by lab ones (tilt
    1-2 deg, uneven light, JPEG, 1 % load-cell noise, a 20 um crosshead zero error): same verdict."""
    answers = []
    for label, kw in (("ideal", dict(camera="ideal", load_noise=0.0)),
                      ("lab", dict(camera="lab", load_noise=0.01, displacement_offset_m=2e-5))):
        o = TwinOptions(config=None, profile="tiny", mechanism=mechanism, strength=strength, seed=4,
                        out=tmp_path / f"rec_{label}", truth=tmp_path / "truth" / f"{label}.json", levels=LEVELS,
                        conceal=False, piles=5, mats=3, work=tmp_path / "work", **kw)
        make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
        d = diagnose(options(tmp_path, o.out, out=tmp_path / f"diag_{label}"), simulate=twin_fakes.fake_simulate,
                     log=lambda m: None)
        answers.append((d["mismatch"], d["verdict"], d["mechanism"]))
    assert answers[0] == answers[1], answers
    if mechanism != "none":
        assert answers[0][2] == mechanism


def test_a_parameter_error_is_called_so_without_paying_for_signatures(tmp_path):
    """Recordings of the baseline model at another X9 (0.15 instead of the calibrated 0.544: the
    fake's piles 16 deg flatter): re-tuning X9 absorbs it; no signature run is simulated."""
    levels = json.loads(LEVELS.read_text())
    levels["calibrated"]["X9"] = 0.15
    other = tmp_path / "other_levels.json"
    other.write_text(json.dumps(levels))
    o = TwinOptions(config=None, profile="tiny", mechanism="none", strength=0.0, seed=4, out=tmp_path / "rec",
                    truth=tmp_path / "truth" / "t.json", levels=other, conceal=False, piles=5, mats=3)
    make_twin(o, simulate=twin_fakes.fake_simulate, log=lambda m: None)
    twin_fakes.CALLS.clear()
    result = diagnose(options(tmp_path, o.out, parameters=["X9", "force_factor"]),
                      simulate=twin_fakes.fake_simulate, log=lambda m: None)
    assert result["mismatch"] and result["verdict"] == "parameter error" and result["mechanism"] is None
    assert "re-tuning the baseline parameters" in result["summary"] and "parameter error" in result["summary"]
    # the linear step (secant at +0.5 coded) undershoots; re-simulated Gauss-Newton steps find X9
    steps = result["baseline_resimulated"]["steps"]
    assert steps[-1]["baseline"]["X9"] == pytest.approx(0.15, abs=0.05)
    # the baseline (3 seeds x 2 tests), the sensitivities (X9: 2 tests, force_factor: the mat) and the
    # re-simulated baseline refits (both tests each step): no signature run
    assert len(twin_fakes.CALLS) == result["runs"]["simulated"] == 6 + 9 + 6 * len(steps)
    assert not result["candidates"]


def test_a_signature_at_more_seeds_pays_only_its_new_seeds_and_keeps_the_first_ones(agglomerated, tmp_path):
    """Rule 5's measurement (demcal.diagnose.settle): a signature re-measured at twice the seeds
    reuses the diagnosis' N paired runs and pays N baseline + N mechanism runs at the new seeds."""
    from demcal.diagnose.diagnosis import KIND_OF_TEST, Runner, _located, baseline_folders, prepare, \
        signature_seeds, signatures_of
    from demcal.diagnose.settle import SETTLE_SEEDS_FACTOR
    from demcal.diagnose.simulate import seeds
    tmp, rec, *_ = agglomerated
    quiet = lambda m: None  # noqa: E731
    o = options(tmp, rec, out=tmp_path / "more")  # the first diagnosis' cache
    s = prepare(o, quiet)
    runner = Runner(s, o, quiet, twin_fakes.fake_simulate)
    t = ev.table(_located(s, baseline_folders(s, runner), o.alpha, quiet)[0])
    few, few_se, _ = signatures_of(s, runner, t, ["agglomerates"], quiet, kinds={"bending"})
    before = s.counts["simulated"]
    more = frozenset({("agglomerates", "bending")})
    assert signature_seeds(s, "agglomerates", "bending", more) == seeds(SETTLE_SEEDS_FACTOR * 3, s.seeds[0])
    assert signature_seeds(s, "agglomerates", "repose", more) == s.seeds
    many, many_se, _ = signatures_of(s, runner, t, ["agglomerates"], quiet, kinds={"bending"}, more=more)
    assert s.counts["simulated"] - before == 2 * 3  # 3 new seeds, each with and without the mechanism
    bending = np.array([KIND_OF_TEST[k[0]] == "bending" for k in t.keys])
    assert bending.any() and not np.allclose(many_se["agglomerates"][bending], few_se["agglomerates"][bending])
    assert np.all(many["agglomerates"][~bending] == 0)  # the pile was not asked for
    again = s.counts["simulated"]
    signatures_of(s, runner, t, ["agglomerates"], quiet, kinds={"bending"}, more=more)
    assert s.counts["simulated"] == again  # cached: nothing paid twice


def test_a_concealed_signature_hides_the_headline_numbers_and_keeps_the_rest(agglomerated, tmp_path):
    """demcal.diagnose.concealed on the fake (angle +10 deg and peak +30 % per unit strength): at
    S_c the secant loops move X9 and force_factor until the mean angle and the peak match the
    baseline again, so the concealed signature is ~0 there, while the plain one is not."""
    from demcal.diagnose.concealed import S_C, concealed_signature
    from demcal.diagnose.diagnosis import Runner, _located, baseline_folders, prepare, signatures_of
    tmp, rec, *_ = agglomerated
    quiet = lambda m: None  # noqa: E731
    o = options(tmp, rec, out=tmp_path / "concealed")
    s = prepare(o, quiet)
    runner = Runner(s, o, quiet, twin_fakes.fake_simulate)
    base = baseline_folders(s, runner)
    t = ev.table(_located(s, base, o.alpha, quiet)[0])
    sig, se, record = concealed_signature(s, runner, t, "agglomerates", base, quiet)
    plain, _, _ = signatures_of(s, runner, t, ["agglomerates"], quiet)
    angle = t.keys.index(("pile", "repose angle"))
    assert record["angle"]["converged"] and record["levels"]["X9"] < s.levels["X9"]  # steeper piles hidden
    assert record["peak"]["converged"] and record["peak"]["to"] < record["peak"]["from"]  # stronger mats hidden
    tol = record["angle"]["tolerance"] / S_C
    assert abs(sig[angle]) <= tol + 1e-9 and abs(plain["agglomerates"][angle]) > 3 * tol
    assert np.all(np.isfinite(se)) and se[angle] > 0
