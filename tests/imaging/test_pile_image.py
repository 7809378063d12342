import cv2
import numpy as np
import pytest

from demcal.errors import UserError
from demcal.imaging.pile_image import annotate, measure_image_angle, measure_photo
from tests.imaging.synthetic import BG, FG, trapezoid_image

TOL = 0.5  # deg


@pytest.mark.parametrize(
    "left,right,plateau",
    [(25.0, 25.0, 0.0), (37.36, 37.36, 0.0), (45.0, 45.0, 0.0), (28.0, 41.5, 0.0), (33.0, 38.0, 160.0)],
)
def test_known_slopes_with_noise(left, right, plateau):
    img = trapezoid_image(left, right, plateau_px=plateau, seed=int(left * 10))
    res = measure_image_angle(img)
    assert res.angle_left_deg == pytest.approx(left, abs=TOL)
    assert res.angle_right_deg == pytest.approx(right, abs=TOL)
    assert res.angle_deg == pytest.approx((left + right) / 2, abs=TOL)
    assert res.polarity == "dark"
    # lowest pile row: noise along the bottom edge may push it down by up to the blur size
    assert 600 <= res.floor_row <= 605
    # the opening also blunts a sharp apex by a few pixels
    assert res.pile_height_px == pytest.approx(300, abs=6)
    assert res.left.r_squared > 0.99 and res.right.r_squared > 0.99


def test_left_and_right_are_not_swapped():
    res = measure_image_angle(trapezoid_image(26.0, 44.0))
    assert res.angle_left_deg < 30 < 40 < res.angle_right_deg
    assert res.left_line[0][0] < res.apex_col < res.right_line[0][0]  # toe ends on each side


def test_inverted_polarity_gives_same_angles():
    img = trapezoid_image(31.0, 39.0, seed=7)
    dark = measure_image_angle(img)
    light = measure_image_angle(255 - img)
    assert light.polarity == "light"
    assert light.angle_left_deg == pytest.approx(31.0, abs=TOL)
    assert light.angle_right_deg == pytest.approx(39.0, abs=TOL)
    assert light.angle_left_deg == pytest.approx(dark.angle_left_deg, abs=0.1)
    forced = measure_image_angle(255 - img, polarity="light")
    assert forced.angle_deg == pytest.approx(light.angle_deg)


def test_colour_image_and_speckle_distractors():
    img = trapezoid_image(35.0, 35.0, seed=3)
    cv2.circle(img, (100, 100), 20, FG, -1)  # dirt on the lens / a stray particle in the air
    cv2.rectangle(img, (1250, 50), (1300, 90), FG, -1)
    res = measure_image_angle(cv2.cvtColor(img, cv2.COLOR_GRAY2BGR))
    assert res.angle_left_deg == pytest.approx(35.0, abs=TOL)
    assert res.angle_right_deg == pytest.approx(35.0, abs=TOL)


def test_visible_table_cut_off_by_floor_row():
    img = trapezoid_image(30.0, 40.0, table=True, seed=5)
    res = measure_image_angle(img, floor_row=600)
    assert res.floor_row == 600
    assert res.angle_left_deg == pytest.approx(30.0, abs=TOL)
    assert res.angle_right_deg == pytest.approx(40.0, abs=TOL)


def test_toe_fraction_changes_the_zone():
    img = trapezoid_image(35.0, 35.0)
    a = measure_image_angle(img, toe_fraction=0.15, crest_fraction=0.85)
    b = measure_image_angle(img, toe_fraction=0.3, crest_fraction=0.7)
    assert b.left.n_points < a.left.n_points
    assert b.left.h_low == pytest.approx(0.3 * b.pile_height_px)


def test_pixel_size_scales_height_only():
    img = trapezoid_image(35.0, 35.0)
    res = measure_image_angle(img, pixel_size_m=0.001)
    assert res.pile_height_m == pytest.approx(0.300, abs=0.006)
    assert res.to_dict()["pile_height_m"] == res.pile_height_m


def test_blank_image_raises():
    with pytest.raises(UserError, match="uniform"):
        measure_image_angle(np.full((200, 300), 128, np.uint8))
    with pytest.raises(UserError, match="non-empty"):
        measure_image_angle(np.zeros((0, 0), np.uint8))


def test_tiny_blob_is_no_pile():
    img = np.full((400, 600), BG, np.uint8)
    cv2.circle(img, (300, 380), 3, FG, -1)
    with pytest.raises(UserError, match="no pile found"):
        measure_image_angle(img)


def test_wrong_forced_polarity_is_reported():
    with pytest.raises(UserError, match="polarity"):
        measure_image_angle(trapezoid_image(35.0, 35.0), polarity="light")


def test_annotate_draws_lines():
    img = trapezoid_image(30.0, 40.0)
    res = measure_image_angle(img)
    out = annotate(img, res)
    assert out.shape == img.shape + (3,) and out.dtype == np.uint8
    base = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    for (c0, r0), (c1, r1) in (res.left_line, res.right_line):
        for t in (0.3, 0.5, 0.7):  # points along the fitted line are red now
            c, r = round(c0 + t * (c1 - c0)), round(r0 + t * (r1 - r0))
            assert tuple(out[r, c]) != tuple(base[r, c])
            assert out[r, c, 2] > 150 and out[r, c, 1] < 100
    assert np.array_equal(annotate(img, res), out)  # deterministic


def test_measure_photo_roundtrip(tmp_path):
    img = trapezoid_image(29.0, 36.0)
    photo = tmp_path / "pile.png"
    cv2.imwrite(str(photo), img)
    out_png = tmp_path / "out" / "annotated.png"
    res = measure_photo(photo, out_png=out_png)
    assert res.angle_left_deg == pytest.approx(29.0, abs=TOL)
    assert res.angle_right_deg == pytest.approx(36.0, abs=TOL)
    written = cv2.imread(str(out_png))
    assert written is not None and written.shape == img.shape + (3,)


def test_measure_photo_bad_files(tmp_path):
    with pytest.raises(UserError, match="not found"):
        measure_photo(tmp_path / "missing.png")
    junk = tmp_path / "junk.png"
    junk.write_text("not an image")
    with pytest.raises(UserError, match="cannot read"):
        measure_photo(junk)
    blank = tmp_path / "blank.png"
    cv2.imwrite(str(blank), np.full((50, 80), 255, np.uint8))
    with pytest.raises(UserError, match=r"blank\.png.*uniform"):
        measure_photo(blank)
