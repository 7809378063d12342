"""A rendered photo of a sphere pile at a known scale gives back the pile's profile within one
particle radius and its angle within 1 deg of the geometric one, also after a camera tilt,
uneven lighting and JPEG compression (the degradations a lab photo brings)."""
import math

import cv2
import numpy as np
import pytest
from scipy.spatial import cKDTree

from demcal.imaging.profile import pile_profile
from demcal.imaging.render import render_front_view
from demcal.measure.pile_geometry import geometric_angle
from tests.imaging.synthetic import sphere_cone

RADIUS = 0.002  # m, the particles of sphere_cone
PX = 0.0004  # m per pixel: a fifth of the radius


@pytest.fixture(scope="module")
def pile():
    df = sphere_cone(37.0, radius=RADIUS, seed=3, rolled_out=100)
    return df, render_front_view(df, pixel_size_m=PX), geometric_angle(df, n_half_planes=2)


def true_outline(df, step=PX / 4):
    """Exact upper outline of the discs seen in the azimuth-0 view (u = x): dense (u, h) points."""
    u, z, r = (df[c].to_numpy() for c in ("x", "z", "radius"))
    grid = np.arange((u - r).min(), (u + r).max(), step)
    h = np.full(grid.size, 0.0)
    for i in range(0, u.size, 500):
        dx = grid[None, :] - u[i:i + 500, None]
        top = z[i:i + 500, None] + np.sqrt(np.clip(r[i:i + 500, None] ** 2 - dx**2, 0, None))
        top[np.abs(dx) > r[i:i + 500, None]] = 0.0
        h = np.maximum(h, top.max(axis=0))
    return grid, h


def degrade(img, *, tilt_deg, lighting, jpeg_quality):
    pad = 40  # room for the rotation, like a photo framed with a margin
    im = cv2.copyMakeBorder(img, pad, pad, pad, pad, cv2.BORDER_CONSTANT, value=255)
    rows, cols = im.shape
    rot = cv2.getRotationMatrix2D((cols / 2, rows / 2), tilt_deg, 1.0)
    im = cv2.warpAffine(im, rot, (cols, rows), flags=cv2.INTER_LINEAR, borderValue=255)
    if lighting:  # a lamp on the right: the left of the picture 45 % darker, the bottom a little too
        yy, xx = np.mgrid[0:rows, 0:cols]
        gain = 0.55 + 0.45 * (xx / cols) * (1 - 0.3 * yy / rows)
        im = np.clip(im * gain + 20 * (1 - gain), 0, 255).astype(np.uint8)
    if jpeg_quality:
        ok, buf = cv2.imencode(".jpg", im, [cv2.IMWRITE_JPEG_QUALITY, jpeg_quality])
        im = cv2.imdecode(buf, cv2.IMREAD_UNCHANGED)
    return im


def profile_distance(prof, grid, h_true):
    """Largest distance from an image profile point to the true outline, after matching the
    horizontal position (the image profile is relative to its apex; the tilt moves the pile)."""
    keep = prof.h_m > 0
    r, h = prof.r_m[keep], prof.h_m[keep]
    # area centroids line the two up: steadier than the apex of a lumpy top
    shift = np.trapezoid(h_true * grid, grid) / np.trapezoid(h_true, grid) - np.trapezoid(h * r, r) / np.trapezoid(h, r)
    tree = cKDTree(np.column_stack([grid, h_true])[h_true > 0])
    dist, _ = tree.query(np.column_stack([r + shift, h]))
    return float(dist.max())


@pytest.mark.parametrize("tilt_deg,lighting,jpeg", [(0.0, False, 0), (1.5, True, 70), (-2.0, True, 60)])
def test_photo_profile_and_angle(pile, tilt_deg, lighting, jpeg):
    df, img, geo = pile
    photo = img if tilt_deg == 0 and not lighting and not jpeg else degrade(img, tilt_deg=tilt_deg, lighting=lighting, jpeg_quality=jpeg)
    prof = pile_profile(photo, pixel_size_m=PX)
    assert prof.angle_deg == pytest.approx(geo.angle_deg, abs=1.0)
    assert prof.angle.angle_left_deg == pytest.approx(geo.angle_left_deg, abs=1.0)
    assert prof.angle.angle_right_deg == pytest.approx(geo.angle_right_deg, abs=1.0)
    assert prof.tilt_deg == pytest.approx(-tilt_deg, abs=0.3)  # the tilt found and removed
    grid, h_true = true_outline(df)
    assert profile_distance(prof, grid, h_true) <= RADIUS
    assert prof.pile_height_m == pytest.approx(h_true.max(), abs=RADIUS)
    assert (prof.r_m < -0.05).any() and (prof.r_m > 0.05).any()  # both flanks, whole profile


def test_overhang_is_seen_in_the_outline(pile):
    """A lump sticking out of the right flank is a face steeper than 90 deg."""
    from demcal.diagnose.pile import overhang_fraction
    _, img, _ = pile
    plain = pile_profile(img, pixel_size_m=PX)
    lumpy = img.copy()
    row, col = lumpy.shape[0] - 60, int(np.flatnonzero(lumpy[lumpy.shape[0] - 60] == 0).max())
    cv2.rectangle(lumpy, (col - 5, row - 12), (col + 25, row), 0, -1)  # a ledge 25 px out from the flank
    bumpy = pile_profile(lumpy, pixel_size_m=PX, level=False)
    assert overhang_fraction(bumpy) > overhang_fraction(plain) + 0.01
