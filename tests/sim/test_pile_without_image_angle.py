"""A pile whose rendered front views cannot be measured (material lifted with a sticky cylinder
wall stands as a shell: seen in the wall-adhesion twin, 2026-12-21) keeps its geometric angle when
the study measures that one, and fails the run when the study measures the image angle."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

from demcal.errors import UserError
from demcal.sim import repose_cli

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "imaging"))
from synthetic import sphere_cone  # noqa: E402


@pytest.fixture
def pile_csv(tmp_path):
    path = tmp_path / "particles.csv"
    sphere_cone(32.0).to_csv(path, index=False)
    return path


def _unmeasurable(*args, **kwargs):
    raise UserError("image angle: only 1 of 4 front views could be measured; no descending flank")


def test_geometric_angle_kept_and_image_angle_none_with_its_reason(pile_csv, tmp_path, monkeypatch):
    import demcal.imaging.render as render
    monkeypatch.setattr(render, "measure_front_views", _unmeasurable)
    out = repose_cli.measure_pile(pile_csv, tmp_path / "pile.png", image_required=False)
    assert abs(out["angle_deg"] - 32.0) < 3.0
    assert out["angle_image_deg"] is None and "front views" in out["image"]["error"]
    assert (tmp_path / "pile.png").stat().st_size > 0  # the render is still there to look at


def test_the_run_fails_when_the_image_angle_is_the_study_measure(pile_csv, tmp_path, monkeypatch):
    import demcal.imaging.render as render
    monkeypatch.setattr(render, "measure_front_views", _unmeasurable)
    with pytest.raises(UserError, match="front views"):
        repose_cli.measure_pile(pile_csv, tmp_path / "pile.png", image_required=True)
