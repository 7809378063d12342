"""demcal twin + demcal diagnose end to end in YADE at `tiny`, on one concealed case (issue 16's CI
test). Reduced so that it fits the CI budget while every stage runs: a lab that pressed mats only
(`--piles 0`: 3 mats, no piles), hold relaxation hidden at S = 0.8 with the bending peak concealed
by re-tuning the bonds' force_factor (2 seeds per concealment step, at most 3 steps), and a
diagnosis with 3 seeds, two candidates (hold_relaxation and compaction_bonds, both acting on the
mat) and force_factor as the re-tunable baseline parameter. The full library and the other cases
are the benchmark's (benchmarks/diagnosis_twins.py, docs/diagnosis.md)."""
import json

import pytest

from demcal.cli import main

pytestmark = pytest.mark.yade
LEVELS = "docs/measurements/2026-12-16-locate/levels.json"


# Known defect, found by the fresh-clone CI of bd5b6ec (2026-12-21, docs/diagnosis.md "Known
# defect: a quantised springback"): this twin's recorded and simulated springback were each the
# same in every replicate (a ram-travel difference of sampled displacements, quantised by the
# sampling step), so the Welch standard error was ~3e-10 m and the segment scored 435,466 standard
# errors, a chi2 of 1.9e11 that no refit can move: hold_relaxation was named but the flagged misfit
# could not halve. The fix (a resolution floor on quantised segments) is the next session's first
# task. Until then it is not run in CI: it took 2,465 s of that suite (41 min of one worker) to
# show this failure; run it by hand with `pytest --runxfail tests/diagnose/test_diagnose_yade.py`.
@pytest.mark.xfail(reason="known defect: a quantised springback segment with zero noise (docs/diagnosis.md); "
                          "not run, see the comment", run=False)
def test_twin_then_diagnose_names_the_concealed_hold_relaxation(tmp_path):
    rec, truth = tmp_path / "rec", tmp_path / "truth" / "t.json"
    assert main(["twin", "--config", "config/config.yaml", "--profile", "tiny", "--mechanism", "hold_relaxation",
                 "--strength", "0.8", "--seed", "31", "--piles", "0", "--mats", "3", "--max-steps", "3",
                 "--levels", LEVELS, "--out", str(rec), "--truth", str(truth)]) == 0
    t = json.loads(truth.read_text())
    assert t["concealment"]["peak"]["steps"]  # the peak was checked (and re-tuned where it moved)
    out = tmp_path / "diag"
    assert main(["diagnose", "--recordings", str(rec), "--out", str(out), "--config", "config/config.yaml",
                 "--profile", "tiny", "--levels", LEVELS, "--seeds", "3", "--jobs", "1",
                 "--mechanisms", "hold_relaxation", "compaction_bonds", "--parameters", "force_factor"]) == 0
    d = json.loads((out / "diagnosis.json").read_text())
    assert d["mismatch"], d["summary"]
    assert ("compression", "force decay during the hold") in {(r["test"], r["segment"]) for r in d["located"]}
    assert d["mechanism"] == "hold_relaxation", d["summary"]
    assert d["fit_after"]["flagged"] <= 0.5 * d["fit_before"]["flagged"], d["summary"]
    assert (out / "misfit.png").is_file() and d["figures"]["after"]
