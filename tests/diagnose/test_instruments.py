"""The twin's camera and load cell: seeded (same rng, same photo and curve), the photo measures
like the exact render after tilt, light and JPEG, and the logged curves keep their phases, the
lab sampling interval and the stated noise."""
from types import SimpleNamespace

import cv2
import numpy as np
import pytest

from demcal.diagnose.instruments import draw_shot, log_bending, log_compression, take_photo
from demcal.diagnose.simulated import pile_photo
from demcal.imaging.profile import pile_profile
from demcal.imaging.render import front_view_floor_row
from tests.diagnose import synthetic as syn
from tests.diagnose.run_folders import cone
from tests.diagnose.twin_fakes import sim_clock_compression

PX = 0.25e-3


def test_camera_is_seeded_and_measures_like_the_render():
    img = pile_photo(cone(37.0, 4), PX)
    exact = pile_profile(img, pixel_size_m=PX, floor_row=front_view_floor_row(img))
    shots = [draw_shot(np.random.default_rng(9)) for _ in range(2)]
    assert shots[0] == shots[1] and 1.0 <= abs(shots[0].tilt_deg) <= 2.0 and 70 <= shots[0].jpeg_quality <= 90
    a, b = (take_photo(img, shots[0], np.random.default_rng(3)) for _ in range(2))
    assert a == b and a[:2] == b"\xff\xd8"  # the same JPEG bytes
    photo = cv2.imdecode(np.frombuffer(a, np.uint8), cv2.IMREAD_UNCHANGED)
    prof = pile_profile(photo, pixel_size_m=PX)
    assert prof.angle_deg == pytest.approx(exact.angle_deg, abs=1.0)
    assert prof.tilt_deg == pytest.approx(-shots[0].tilt_deg, abs=0.3)


def curve():
    df = sim_clock_compression(np.random.default_rng(1), 100.0, 1200.0)
    phase = df["phase"].replace({"compress": "press"}).to_numpy(dtype=object)
    return SimpleNamespace(time_s=df.time_s.to_numpy(), displacement_m=df.displacement_m.to_numpy(),
                           force_N=df.force_N.to_numpy(), phase=phase)


def test_compression_logged_at_the_lab_rate_with_its_noise():
    c = curve()
    quiet = log_compression(c, lab_dt_s=0.1, press_clock=100.0, hold_clock=1200.0, noise_share=0.0,
                            rng=np.random.default_rng(0))
    noisy = log_compression(c, lab_dt_s=0.1, press_clock=100.0, hold_clock=1200.0, noise_share=0.005,
                            rng=np.random.default_rng(0))
    assert list(dict.fromkeys(quiet.phase)) == ["press", "hold", "unload"]
    assert (np.diff(quiet.time_s) > 0).all()
    hold = quiet[quiet.phase == "hold"]
    assert np.diff(hold.time_s).mean() == pytest.approx(0.1 / 1200.0, rel=1e-6)  # 10 Hz of lab time
    assert len(hold) == pytest.approx(60 / 0.1, abs=2)  # the 60 s lab hold
    press = quiet[quiet.phase == "press"]
    assert (np.diff(press.displacement_m) >= 0).all()
    resid = noisy.force_N - quiet.force_N
    assert resid.std() == pytest.approx(0.005 * quiet.force_N.max(), rel=0.1)


def test_bending_logged_every_step_of_pin_travel():
    b = syn.bending(np.random.default_rng(2))
    df = log_bending(b, step_m=1.6667e-5, noise_share=0.005, rng=np.random.default_rng(0))
    assert np.diff(df.displacement_m) == pytest.approx(1.6667e-5)
    assert df.stress_Pa.max() == pytest.approx(b.stress_Pa.max(), rel=0.02)
