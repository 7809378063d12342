"""`demcal twin` in real YADE, the smallest case: the baseline model (mechanism none), 2 tiny piles,
no mats, no concealment; the folder loads and the recorded angles are the runs' geometric angles."""
import json
from pathlib import Path

import pytest

from demcal.cli import main
from demcal.diagnose.simulated import load_repose_run
from demcal.recordings.load import load_recordings
from tests.physics.yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, pytest.mark.slow, requires_yade]


def test_null_twin_two_tiny_piles(tmp_path):
    out, truth = tmp_path / "rec", tmp_path / "truth.json"
    argv = ["twin", "--config", "config/config.yaml", "--profile", "tiny", "--mechanism", "none", "--seed", "0",
            "--levels", "docs/measurements/2026-12-16-locate/levels.json", "--out", str(out), "--truth", str(truth),
            "--piles", "2", "--no-bending", "--no-conceal"]
    assert main(argv) == 0
    rec = load_recordings(out)
    t = json.loads(truth.read_text())
    assert len(rec.photos) == 2 and t["seeds"]["piles"] == [20000, 20001]
    runs = [load_repose_run(Path(f), pixel_size_m=0.25e-3) for f in t["runs"]["piles"]]
    assert rec.angle_deg.repeats == pytest.approx([round(r.angle_deg, 2) for r in runs], abs=0.006)
    for photo, run in zip(rec.photos, runs):  # tilted, unevenly lit JPEG: measured like the exact render
        assert photo.profile.angle_deg == pytest.approx(run.profile.angle_deg, abs=1.0)
        assert abs(photo.profile.tilt_deg) >= 0.8
