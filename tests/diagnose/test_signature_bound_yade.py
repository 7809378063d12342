"""The signature bound on a real case (issue 16's cold cost): the kept twin hold_relaxation-0.8
diagnosed from the kept run cache, by default and with --all-signatures, gives the same answer
(verdict, name, strength, flagged misfit after the refit) while the default rests on fewer runs:
the pile signatures of capillary bridges and consolidation adhesion, which cannot reach the named
mechanism's dAIC, are left out with the reason. Nothing is simulated when the kept runs match this
machine's scene code and math path; otherwise it is skipped (as the corrupted-recordings test)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from demcal.diagnose.run_archive import unpack

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import diagnosis_cost as dc  # noqa: E402
import diagnosis_twins as tw  # noqa: E402

pytestmark = pytest.mark.yade


def test_the_bound_keeps_the_answer_and_pays_fewer_runs(tmp_path):
    counts = unpack(tw.KEPT / tw.ARCHIVE, tmp_path / "cache", log=lambda m: None)
    if counts["other_code"]:
        pytest.skip(f"kept runs made by other scene code or math path ({counts}): benchmarks/diagnosis_twins.py")
    case = "hold_relaxation-0.8"
    try:  # --cached-only: a gap in the kept runs fails here at once, not after ~40 min of simulation
        bounded = dc.diagnose(case, tmp_path / "bounded", tmp_path / "cache", ["--cached-only"])
        every = dc.diagnose(case, tmp_path / "all", tmp_path / "cache", ["--all-signatures", "--cached-only"])
    except subprocess.CalledProcessError as e:
        log = Path(f"{e.cmd[e.cmd.index('--out') + 1]}.log").read_text()
        pytest.fail(f"the kept run cache lacks runs this diagnosis needs:\n{log[-1500:]}\nrefill it: "
                    f"benchmarks/diagnosis_cost.py --cases {case}, then pack the cache (docs/measurements/diagnosis-twins)")
    assert bounded["runs"]["simulated"] == 0 == every["runs"]["simulated"]
    assert dc.answer(bounded) == dc.answer(every) and bounded["mechanism"] == "hold_relaxation"
    left = bounded["not_measured"]
    assert {"capillary_bridges", "consolidation_adhesion"} <= set(left), left
    assert all("cannot change the verdict" in left[m] for m in ("capillary_bridges", "consolidation_adhesion"))
    assert set(bounded["run_folders"]) < set(every["run_folders"])
    assert not any("/repose/capillary_bridges-" in f for f in bounded["run_folders"])
    cost_b, cost_a = dc.cost(bounded, tmp_path / "cache"), dc.cost(every, tmp_path / "cache")
    assert cost_b["by_stage"]["signatures"] < cost_a["by_stage"]["signatures"]
    assert cost_b["by_stage"]["baseline"] == cost_a["by_stage"]["baseline"]
