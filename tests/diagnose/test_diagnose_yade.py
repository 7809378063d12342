"""demcal twin + demcal diagnose end to end in YADE at `tiny`, on one concealed case (issue 16's CI
test). Reduced so that it fits the CI budget while every stage runs: a lab that pressed mats only
(`--piles 0`: 3 mats, no piles), hold relaxation hidden at S = 0.8 with the bending peak concealed
by re-tuning the bonds' force_factor (2 seeds per concealment step, at most 3 steps), and a
diagnosis with 3 seeds, two candidates (hold_relaxation and compaction_bonds, both acting on the
mat) and force_factor as the re-tunable baseline parameter. The full library and the other cases
are the benchmark's (benchmarks/diagnosis_twins.py, docs/diagnosis.md)."""
import json
from pathlib import Path

import pytest

from demcal.cli import main
from demcal.diagnose.run_archive import unpack

pytestmark = pytest.mark.yade
LEVELS = "docs/measurements/2026-12-16-locate/levels.json"
# 2026-12-21 15:32 with the kept cache (this machine's math path): 1 passed in 31 min on 2 cores
# shared with two other YADE jobs; the diagnosis simulated 9 runs (the two refits), 18 cached.
# the twins benchmark's packed run cache (same config, profile, levels and seeds): the baseline mats,
# force_factor's sensitivity and the two signatures come from it where this machine's math path and
# scene code match (unpack leaves other runs out); elsewhere the diagnosis runs cold (~40 min of CPU)
KEPT_CACHE = Path(__file__).resolve().parents[2] / "docs" / "measurements" / "diagnosis-twins" / "run_cache"
# this test's own runs (docs/measurements/diagnosis-ci-case/README.md): the twin's (its baseline
# mats, concealment steps and recorded mats) and the diagnosis' refits, made by this test on
# 2026-12-24. Unpacked only where their scene code and math path are this machine's: then nothing
# is simulated and the test checks every stage's code on real runs in a minute instead of ~30 min
# of the CI; after any change of yade_scripts/ it simulates them again, as before.
CI_KEPT = KEPT_CACHE.parents[1] / "diagnosis-ci-case"


# Found by the fresh-clone CI of bd5b6ec (2026-12-21, docs/diagnosis.md "A quantised springback"):
# without the resolution floor every replicate's springback fell on one sampling step and the
# segment scored 435,466 standard errors, a misfit no refit could halve. With it (2026-12-21,
# `pytest --basetemp /tmp/diag_ci tests/diagnose/test_diagnose_yade.py`, 48 min on 2 shared cores):
# springback chi2 9.0 (not flagged), the flagged hold decay 13,317 -> 6.3 after the refit.
def test_twin_then_diagnose_names_the_concealed_hold_relaxation(tmp_path):
    rec, truth = tmp_path / "rec", tmp_path / "truth" / "t.json"
    for kept, into in ((CI_KEPT / "twin_runs", tmp_path / "truth" / "t_work"), (KEPT_CACHE, tmp_path / "cache"),
                       (CI_KEPT / "run_cache", tmp_path / "cache")):
        if kept.is_dir():
            print(f"kept runs {kept.name} of {kept.parent.name}:", unpack(kept, into, log=lambda m: None))
    assert main(["twin", "--config", "config/config.yaml", "--profile", "tiny", "--mechanism", "hold_relaxation",
                 "--strength", "0.8", "--seed", "31", "--piles", "0", "--mats", "3", "--max-steps", "3",
                 "--levels", LEVELS, "--out", str(rec), "--truth", str(truth)]) == 0
    t = json.loads(truth.read_text())
    assert t["concealment"]["peak"]["steps"]  # the peak was checked (and re-tuned where it moved)
    out = tmp_path / "diag"
    assert main(["diagnose", "--recordings", str(rec), "--out", str(out), "--config", "config/config.yaml",
                 "--profile", "tiny", "--levels", LEVELS, "--seeds", "3", "--jobs", "1",
                 "--cache", str(tmp_path / "cache"),
                 "--mechanisms", "hold_relaxation", "compaction_bonds", "--parameters", "force_factor"]) == 0
    d = json.loads((out / "diagnosis.json").read_text())
    assert d["mismatch"], d["summary"]
    assert ("compression", "force decay during the hold") in {(r["test"], r["segment"]) for r in d["located"]}
    assert d["mechanism"] == "hold_relaxation", d["summary"]
    assert d["fit_after"]["flagged"] <= 0.5 * d["fit_before"]["flagged"], d["summary"]
    assert (out / "misfit.png").is_file() and d["figures"]["after"]
    print("runs:", d["runs"])
