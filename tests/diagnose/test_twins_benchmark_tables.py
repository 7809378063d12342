"""The twins benchmark's bookkeeping (no YADE): which cases a recording design counts, and that the
totals count a design's own rows and nothing else. A 5-mat table that counted the 3-mat cases, or
a 3-mat table that counted the 5-mat variants, would report an identification rate the recordings
of that design did not earn."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import diagnosis_twins as tw  # noqa: E402


def _row(case: str, true: str, named: str | None, correct: bool) -> dict:
    return {**dict.fromkeys(tw.COLUMNS), "case": case, "true": true, "named": named, "correct": correct,
            "verdict": "named" if named else "no structural mismatch", "reduction": 0.9 if correct else None,
            "diagnosis_cpu_s": 100.0}


def test_design_case_names_the_variant_once():
    assert tw.design_case("null-1", 3) == "null-1"
    assert tw.design_case("null-1", 5) == "null-1-mats5"
    assert tw.design_case("capillary_bridges-0.8-mats5", 5) == "capillary_bridges-0.8-mats5"
    for case in tw.BASE_CASES:  # every base case has a 5-mat variant with its twin's mechanism and seed
        assert tw.CASES[tw.design_case(case, 5)] == tw.CASES[case]
        assert tw.VARIANTS[tw.design_case(case, 5)] == (case, ["--mats", "5"])


def test_each_design_counts_its_own_rows():
    rows3, counted3 = tw.table_cases(3)
    rows5, counted5 = tw.table_cases(5)
    assert counted3 == set(tw.BASE_CASES) and not counted3 & counted5
    assert counted5 == {f"{c}-mats5" for c in tw.BASE_CASES} and set(rows5) == counted5
    assert "capillary_bridges-0.8-mats5" in rows3 and "capillary_bridges-0.8-mats5" not in counted3


def test_totals_count_only_the_designs_cases():
    rows = [_row("null-1-mats5", "none", None, True),
            _row("agglomerates-0.5-mats5", "agglomerates", "agglomerates", True),
            _row("capillary_bridges-0.8-mats5", "capillary_bridges", None, False),
            _row("agglomerates-0.5", "agglomerates", None, False)]  # a 3-mat row: not this design's
    text = "\n".join(tw.totals(rows, tw.table_cases(5)[1]))
    assert "identification: 1 of 2 concealed in-library cases named right" in text
    assert "false claims on null cases: 0 of 1" in text
    assert "flagged misfit at least halved after the refit: 1 of 1" in text
    assert "agglomerates-0.5 -> no structural mismatch" in text  # listed as not counted
    text3 = "\n".join(tw.totals(rows, tw.table_cases(3)[1]))
    assert "identification: 0 of 1 concealed" in text3


def test_a_diagnosis_made_under_another_locate_rule_is_made_again(tmp_path):
    """A verdict from before a locate rule change would otherwise be counted as if made under the
    current rule (2026-12-24: Tarone's family replaced Holm over every test)."""
    import json

    from demcal.diagnose.locate import EARLIER, RULE
    path = tmp_path / "diagnosis.json"
    assert tw._made_under_another_rule(path) is None  # not made yet: simply made
    path.write_text(json.dumps({"verdict": "no structural mismatch"}))  # before the rule was recorded
    assert "until 2026-12-24" in tw._made_under_another_rule(path)
    path.write_text(json.dumps({"verdict": "no structural mismatch", "locate_rule": RULE}))
    assert tw._made_under_another_rule(path) is None
    # Tarone's family with the hold decay from two samples (until the evening of 2026-12-24)
    path.write_text(json.dumps({"verdict": "named", "locate_rule": next(iter(EARLIER))}))
    assert tw._stale_label(path) == " (hold decay from two samples)"


def test_a_weighed_verdict_made_under_another_decide_rule_is_made_again(tmp_path):
    """A name or tie from before rule 4 weighed the signatures' noise (2026-12-24) is made again;
    a verdict that never weighed candidates is not (the decide rule cannot change it)."""
    import json

    from demcal.diagnose.decide import RULE as DECIDE
    from demcal.diagnose.locate import RULE
    from demcal.diagnose.settle import RULE as SETTLE
    path = tmp_path / "diagnosis.json"
    path.write_text(json.dumps({"verdict": "named", "locate_rule": RULE}))
    assert "dAIC alone" in tw._made_under_another_rule(path)
    assert tw._stale_label(path) == " (rule 4 on dAIC alone)"
    path.write_text(json.dumps({"verdict": "no structural mismatch", "locate_rule": RULE}))
    assert tw._made_under_another_rule(path) is None and tw._stale_label(path) == ""
    path.write_text(json.dumps({"verdict": "named", "locate_rule": RULE, "decide_rule": DECIDE}))
    assert tw._made_under_another_rule(path) is None  # rule 5 acts on ties only: a name stands
    path.write_text(json.dumps({"verdict": "tie", "locate_rule": RULE, "decide_rule": DECIDE,
                                "settle_rule": SETTLE}))
    assert tw._made_under_another_rule(path) is None


def test_a_tie_made_before_rule_5_is_made_again(tmp_path):
    """A tie from before rule 5 re-measured a tie's noisiest signature (2026-12-24) is made again."""
    import json

    from demcal.diagnose.decide import RULE as DECIDE
    from demcal.diagnose.locate import RULE
    path = tmp_path / "diagnosis.json"
    path.write_text(json.dumps({"verdict": "tie", "locate_rule": RULE, "decide_rule": DECIDE}))
    assert tw._stale_label(path) == " (no rule 5)"
    path.write_text(json.dumps({"verdict": "unexplained", "locate_rule": RULE, "decide_rule": DECIDE}))
    assert tw._made_under_another_rule(path) is None


def test_kept_diagnoses_come_back_with_their_times_and_never_over_newer_ones(tmp_path):
    import json
    kept, out = tmp_path / "kept", tmp_path / "out"
    for case in ("a", "b"):
        (kept / "cases" / case / "diagnosis-own").mkdir(parents=True)
        (kept / "cases" / case / "diagnosis-own" / "diagnosis.json").write_text(json.dumps({"verdict": "kept"}))
        (kept / "cases" / case / "times.json").write_text(json.dumps({"twin_wall_s": 9.0, "own_diagnosis_wall_s": 300.0}))
        (out / "cases" / case / "recordings").mkdir(parents=True)
        (out / "cases" / case / "times.json").write_text(json.dumps({"twin_wall_s": 9.0}))
    (out / "cases" / "b" / "diagnosis-own").mkdir()  # b was diagnosed again here: that one stays
    (out / "cases" / "b" / "diagnosis-own" / "diagnosis.json").write_text(json.dumps({"verdict": "new"}))
    (out / "cases" / "b" / "times.json").write_text(json.dumps({"twin_wall_s": 9.0, "own_diagnosis_wall_s": 30.0}))
    (kept / "cases" / "c" / "diagnosis-own").mkdir(parents=True)  # no twin in OUT: left alone
    tw._restore_diagnoses(kept, out)
    read = lambda c, f: json.loads((out / "cases" / c / f).read_text())  # noqa: E731
    assert read("a", "diagnosis-own/diagnosis.json")["verdict"] == "kept"
    assert read("a", "times.json")["own_diagnosis_wall_s"] == 300.0
    assert read("b", "diagnosis-own/diagnosis.json")["verdict"] == "new"
    assert read("b", "times.json")["own_diagnosis_wall_s"] == 30.0
    assert not (out / "cases" / "c").exists()


def test_a_twin_whose_re_tuning_missed_a_headline_is_marked_not_concealed():
    ok = {"concealment": {"angle": {"converged": True, "gap": -1.0, "se": 2.0},
                          "peak": {"converged": True, "gap": 10.0, "se": 900.0}}}
    missed = {"concealment": {"angle": {"converged": False, "gap": -10.12, "se": 1.34},
                              "peak": {"converged": True, "gap": 10.0, "se": 900.0}}}
    assert tw.concealed(ok) == "yes" and tw.concealed({}) == "yes"
    assert tw.concealed(missed) == "no: angle -10.1 +- 1.3"
    rows = [{**_row("particle_shape-0.5", "particle_shape", None, False), "concealed": tw.concealed(missed)},
            _row("null-1", "none", None, True)]
    assert any(t.endswith("particle_shape-0.5 (angle -10.1 +- 1.3)") for t in tw.totals(rows))
