"""Simulated run folders read as recordings are: a rendered pile measured like a photo, the
compression curve with the recordings' phase names, the bending curve and strength (no YADE)."""
import json

import numpy as np
import pandas as pd
import pytest

from demcal.diagnose.compression import compression_segments
from demcal.diagnose.simulated import (
    check_one_setting, compression_curve, load_bending_run, load_repose_run, run_kind,
)
from demcal.errors import UserError
from demcal.measure.pile_geometry import geometric_angle
from tests.diagnose.run_folders import RADIUS, cone, write_bending_run, write_repose_run


def test_repose_run_gives_angle_and_photo_profile(tmp_path):
    run = load_repose_run(write_repose_run(tmp_path / "r", seed=4, cone_deg=37.0, angle_deg=36.2))
    assert run.angle_deg == 36.2 and run.seed == 4  # the angle the calibration targets, from result.json
    prof = run.profile
    assert prof.pixel_size_m == pytest.approx(RADIUS / 5)  # default scale: a fifth of the median radius
    geo = geometric_angle(cone(37.0, 4), n_half_planes=2)
    assert prof.angle_deg == pytest.approx(geo.angle_deg, abs=1.5)  # same view, same flank rule
    df = cone(37.0, 4)
    assert prof.pile_height_m == pytest.approx(float((df.z + df.radius).max()), abs=RADIUS)  # metres, floor at 0
    assert prof.r_m.min() < -0.04 and prof.r_m.max() > 0.04  # both flanks of the 0.05 m base
    assert prof.tilt_deg == 0.0  # the render's floor is exact: no tilt fitted


def test_repose_run_at_a_given_pixel_size(tmp_path):
    run = load_repose_run(write_repose_run(tmp_path / "r", seed=1), pixel_size_m=0.0008)
    assert run.profile.pixel_size_m == 0.0008
    assert run.profile.h_m.max() == pytest.approx(run.profile.pile_height_m, abs=0.0008)


def test_compression_phases_mapped_and_bonded_hold_dropped(tmp_path):
    folder = write_bending_run(tmp_path / "b", seed=2)
    raw = pd.read_csv(folder / "compression.csv")
    assert {"compress", "bonded-hold"} <= set(raw.phase)
    c = compression_curve(folder / "compression.csv")
    assert list(dict.fromkeys(c.phase)) == ["press", "hold", "unload"]
    assert len(c.time_s) == (raw.phase != "bonded-hold").sum()
    hold = raw[raw.phase == "hold"].force_N.to_numpy()
    segs = {s.name: s for s in compression_segments([c, c], [c])}
    k = max(1, len(hold) // 10)  # the hold's first and last tenth (compression.HOLD_WINDOW)
    assert segs["force decay during the hold"].sim[0] == pytest.approx((hold[:k].mean() - hold[-k:].mean()) / hold[:k].mean())
    assert segs["peak force"].sim[0] == pytest.approx(raw[raw.phase == "compress"].force_N.max())  # N as written
    assert segs["unloading slope"].sim[0] > 0  # fraction of the unloading force lost per metre


def test_bending_run_strength_and_curve(tmp_path):
    run = load_bending_run(write_bending_run(tmp_path / "b", seed=3))
    table = pd.read_csv(tmp_path / "b" / "bending.csv")
    np.testing.assert_array_equal(run.bending.stress_Pa, table.stress_Pa)
    assert run.strength_Pa == pytest.approx(table.stress_Pa.max())


def test_run_kinds_and_refusals(tmp_path):
    assert run_kind(write_repose_run(tmp_path / "r", seed=1)) == "repose"
    assert run_kind(write_bending_run(tmp_path / "b", seed=1)) == "bending"
    with pytest.raises(UserError, match="not a folder"):
        run_kind(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(UserError, match="no result.json"):
        run_kind(tmp_path / "empty")
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "result.json").write_text("{}")
    with pytest.raises(UserError, match="neither a repose run"):
        run_kind(tmp_path / "other")


def test_runs_of_other_settings_refused(tmp_path):
    a = write_repose_run(tmp_path / "a", seed=1)
    b = write_repose_run(tmp_path / "b", seed=2, levels={"X6": 0.1, "X9": 0.54})
    check_one_setting([a, write_repose_run(tmp_path / "c", seed=3)], "repose")  # seeds alone may differ
    with pytest.raises(UserError, match="'factor_levels' differs"):
        check_one_setting([a, b], "repose")


def test_result_without_angle_refused(tmp_path):
    folder = write_repose_run(tmp_path / "r", seed=1)
    (folder / "result.json").write_text(json.dumps({"seed": 1}))
    with pytest.raises(UserError, match="no finite angle_deg"):
        load_repose_run(folder)


def test_photographed_runs_load_as_recordings(tmp_path):
    """Simulated piles made into a recordings folder read back with the same profile and angle."""
    from demcal.diagnose.photograph import photograph
    from demcal.recordings.load import load_recordings
    runs = [write_repose_run(tmp_path / f"r{s}", seed=s, angle_deg=36.0 + s) for s in (1, 2)]
    photograph(runs, tmp_path / "rec", mm_per_px=0.4)
    rec = load_recordings(tmp_path / "rec")
    assert rec.angle_deg.repeats == (37.0, 38.0)
    assert [p.pixel_size_m for p in rec.photos] == [0.0004, 0.0004]
    direct = load_repose_run(runs[0], pixel_size_m=0.0004).profile
    np.testing.assert_allclose(rec.photos[0].profile.h_m, direct.h_m)
