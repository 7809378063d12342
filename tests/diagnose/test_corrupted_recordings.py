"""The same diagnosis on clean and on corrupted recordings of a concealed twin gives the same answer
(issue 16), on two cases of the twins benchmark, from the runs kept in the repository.

Each twin is measured again from its own YADE runs (docs/measurements/diagnosis-twins/twin_runs)
through an ideal camera and a 0.5 % load cell, and through the lab camera (tilt 1-2 deg, uneven
light, JPEG), a 1 % load cell and a 0.1 mm displacement offset; both are diagnosed blind with the
benchmark's settings and its packed run cache (benchmarks/corrupted_recordings.py made them). The
answer compared (fixed before the runs were made): the verdict, the named mechanism (the clean one
must be the hidden one, where it is: NAMED_RIGHT) and the refitted strength (95 % intervals that
overlap); the located
segments are printed, not compared (a corrupted photo may move a borderline segment). The
runs were made on one math path (docs/reproducibility.md); on a machine with another one they are
not reused and the test is skipped rather than paying ~1 h of simulation: rerun
benchmarks/corrupted_recordings.py there to refill the kept folder."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from demcal.diagnose.run_archive import unpack

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import corrupted_recordings as cr  # noqa: E402
import diagnosis_twins as tw  # noqa: E402

pytestmark = pytest.mark.yade  # no run is simulated when the kept ones match; YADE if some must be
CASES = ("hold_relaxation-0.8", "capillary_bridges-0.8")
# the cases whose clean diagnosis names the hidden mechanism; capillary_bridges-0.8 is missed on
# clean and corrupted recordings alike (nothing beyond the noise: the hold decay is 9.3 se off on
# 2.5 Welch df, docs/diagnosis.md), so for it the test holds that corruption invents nothing
NAMED_RIGHT = ("hold_relaxation-0.8",)


@pytest.mark.parametrize("case", CASES)
def test_corrupted_recordings_same_answer(case, tmp_path):
    kept = tw.KEPT
    if not (kept / "twin_runs" / case).is_dir() or not (kept / "corrupted" / case).is_dir():
        pytest.fail(f"{kept}: no kept twin runs or corrupted-recordings results for {case}; "
                    f"run benchmarks/corrupted_recordings.py --cases {case}")
    counts = unpack(kept / "twin_runs" / case, tmp_path / "truth" / f"{case}_work", log=lambda m: None)
    if counts["other_code"]:
        pytest.skip(f"the kept runs of {case} were made by other scene code or on another math path "
                    f"({counts}); rerun benchmarks/corrupted_recordings.py on this machine")
    unpack(kept / tw.ARCHIVE, tmp_path / "cache", log=lambda m: None)
    answers = {}
    for variant in cr.VARIANTS:
        folder = cr.remeasure(case, variant, tmp_path, log=lambda m: None)
        try:  # --cached-only: a gap in the kept runs fails here at once, not after ~1 h of simulation
            d = cr.diagnose(folder, tmp_path, jobs=2, seeds=3, log=lambda m: None, extra=("--cached-only",))
        except SystemExit as e:
            pytest.fail(f"{case} ({variant}): the kept run cache lacks runs this diagnosis needs ({e}; the missing "
                        f"run is named above); refill it: benchmarks/corrupted_recordings.py --cases {case}")
        answers[variant] = cr.answer(d)
        print(case, variant, answers[variant])
    clean, corrupted = answers["clean"], answers["corrupted"]
    truth = json.loads((tmp_path / "corrupted" / case / "clean" / "truth.json").read_text())
    if case in NAMED_RIGHT:
        assert clean["named"] == truth["mechanism"], clean  # the clean diagnosis is right ...
    assert (corrupted["verdict"], corrupted["named"]) == (clean["verdict"], clean["named"])  # ... and unmoved
    if clean["named"]:
        lo, hi = clean["interval"]
        clo, chi = corrupted["interval"]
        assert clo <= hi and lo <= chi, (clean["interval"], corrupted["interval"])  # the strengths agree
