"""Synthetic conical piles of spheres: geometric angle vs the cone, rendered-image angle vs geometric."""
import numpy as np
import pytest

from demcal.errors import UserError
from demcal.imaging.pile_image import measure_image_angle
from demcal.imaging.render import front_view_floor_row, measure_front_views, render_front_view
from demcal.measure.pile_geometry import geometric_angle
from tests.imaging.synthetic import sphere_cone

PIXEL = 0.0004  # m: a fifth of the particle radius (2 mm)


@pytest.fixture(scope="module", params=[25.0, 34.0, 42.0])
def cone(request):
    return request.param, sphere_cone(request.param, seed=int(request.param))


def test_geometric_angle_matches_cone(cone):
    alpha, df = cone
    g = geometric_angle(df)
    assert g.angle_deg == pytest.approx(alpha, abs=1.5)
    assert g.angle_left_deg == pytest.approx(alpha, abs=1.5)
    assert g.angle_right_deg == pytest.approx(alpha, abs=1.5)
    assert len(g.planes) == 4 and len(g.half_planes) == 8
    assert [p.azimuth_deg for p in g.planes] == [0.0, 45.0, 90.0, 135.0]
    assert 0 < g.spread_deg < 2.0
    # apex of the sphere tops: cone height + one diameter (centres start one radius up);
    # random filling leaves the thin tip nearly empty, so it may come out lower
    apex = 0.1 * np.tan(np.radians(alpha)) + 0.004
    assert 0.9 * apex < g.pile_height_m <= apex


def test_rendered_angle_matches_geometric(cone):
    alpha, df = cone
    g = geometric_angle(df)
    views, images = measure_front_views(df, pixel_size_m=PIXEL)
    assert views.angle_deg == pytest.approx(g.angle_deg, abs=2.0)
    assert views.angle_left_deg == pytest.approx(g.angle_left_deg, abs=2.0)
    assert views.angle_right_deg == pytest.approx(g.angle_right_deg, abs=2.0)
    assert len(views.views) == len(images) == 4
    assert views.views[0].pile_height_m == pytest.approx(g.pile_height_m, abs=2 * PIXEL)


def test_left_right_convention_shared():
    """Steeper on the negative-x side: both measurements must call that side 'left'."""
    df = sphere_cone(30.0, alpha_left_deg=42.0, seed=11)
    g = geometric_angle(df, n_half_planes=2)
    assert g.angle_left_deg == pytest.approx(42.0, abs=1.5)
    assert g.angle_right_deg == pytest.approx(30.0, abs=1.5)
    img = render_front_view(df, pixel_size_m=PIXEL)
    res = measure_image_angle(img, floor_row=front_view_floor_row(img))
    assert res.angle_left_deg == pytest.approx(g.angle_left_deg, abs=2.0)
    assert res.angle_right_deg == pytest.approx(g.angle_right_deg, abs=2.0)
    # the same pile turned by 180 deg: flanks swap in both measurements
    g180 = geometric_angle(df, n_half_planes=2, first_azimuth_deg=180.0)
    assert g180.angle_left_deg == pytest.approx(g.angle_right_deg)
    res180 = measure_image_angle(render_front_view(df, pixel_size_m=PIXEL, azimuth_deg=180.0))
    assert res180.angle_left_deg == pytest.approx(res.angle_right_deg, abs=0.5)


def test_render_geometry_and_determinism():
    df = sphere_cone(34.0, seed=2)
    a = render_front_view(df, pixel_size_m=PIXEL)
    assert a.dtype == np.uint8 and a.ndim == 2
    assert np.array_equal(a, render_front_view(df, pixel_size_m=PIXEL))
    assert a[0].min() == 255 and a[:, 0].min() == 255 and a[:, -1].min() == 255  # margins empty
    assert a[-1].min() == 0  # spheres touch the floor = bottom row
    rows, cols = a.shape
    assert cols % 2 == 0
    # the apex sits over the axis, which is the image centre
    top = np.argmax((a < 128).any(axis=1))
    apex_cols = np.flatnonzero(a[top] < 128)
    assert abs(apex_cols.mean() - cols / 2) < 0.1 / PIXEL * 0.1
    # view_axis 'x' is azimuth 90
    assert np.array_equal(render_front_view(df, pixel_size_m=PIXEL, view_axis="x"),
                          render_front_view(df, pixel_size_m=PIXEL, azimuth_deg=90.0))


def test_single_sphere_rendered_to_scale():
    import pandas as pd
    r = 0.01
    df = pd.DataFrame({"x": [0.02], "y": [0.5], "z": [r], "radius": [r]})
    img = render_front_view(df, pixel_size_m=0.0005, margin_m=0.005)
    dark = img < 128
    assert dark.any(axis=1).sum() == pytest.approx(2 * r / 0.0005, abs=1)  # diameter, px
    assert dark.any(axis=0).sum() == pytest.approx(2 * r / 0.0005, abs=1)
    cols = np.flatnonzero(dark.any(axis=0))
    assert (cols.mean() + 0.5 - img.shape[1] / 2) * 0.0005 == pytest.approx(0.02, abs=0.0005)


def test_render_bad_inputs():
    df = sphere_cone(30.0, seed=3)
    with pytest.raises(UserError, match="pixel_size_m"):
        render_front_view(df, pixel_size_m=0)
    with pytest.raises(UserError, match="pixel_size_m"):
        render_front_view(df, pixel_size_m=1e-7)  # too many pixels: wrong unit
    with pytest.raises(UserError, match="view_axis"):
        render_front_view(df, pixel_size_m=PIXEL, view_axis="z")
    with pytest.raises(UserError, match="radius"):
        render_front_view(df.drop(columns="radius"), pixel_size_m=PIXEL)


def test_geometric_bad_inputs():
    df = sphere_cone(30.0, seed=3)
    with pytest.raises(UserError, match="even"):
        geometric_angle(df, n_half_planes=3)
    with pytest.raises(UserError, match="empty"):
        geometric_angle(df.iloc[:0])
    with pytest.raises(UserError, match="planes could be fitted"):
        geometric_angle(df, step_m=0.2)  # one sample per flank: nothing to fit


def test_particles_lying_apart_are_not_the_pile():
    """Spheres that rolled away and lie alone on the floor (tops at 2 radii, inside the fitted
    height band of a low pile) must not flatten the flank: both measurements drop them."""
    import pandas as pd
    df = sphere_cone(25.0, base_radius=0.03, seed=5, rolled_out=0)
    loose = pd.DataFrame({"x": np.linspace(-0.09, 0.09, 10), "y": 0.0, "z": 0.002, "radius": 0.002})
    loose = loose[np.abs(loose.x) > 0.05]
    both = pd.concat([df, loose], ignore_index=True)
    g, g_loose = geometric_angle(df, n_half_planes=2), geometric_angle(both, n_half_planes=2)
    assert g_loose.angle_deg == pytest.approx(g.angle_deg, abs=1e-9)
    views, _ = measure_front_views(both, pixel_size_m=PIXEL, azimuths_deg=(0.0,))
    assert views.angle_deg == pytest.approx(g_loose.angle_deg, abs=2.0)


def test_section_equals_outline_on_a_cone(cone):
    """On an axisymmetric cone a 3-diameter cross-section and the whole outline agree."""
    alpha, df = cone
    assert geometric_angle(df, depth_m=0.012).angle_deg == pytest.approx(alpha, abs=1.5)


def test_a_flank_rising_outward_is_refused():
    """A thin post with a ramp climbing outward on its right: that flank's line rises outward,
    which no pile flank does; both measurements refuse it instead of reporting a negative angle."""
    import pandas as pd
    rows = [(x, 0.0, z, 0.002) for x in np.arange(0, 0.1, 0.004)
            for z in np.arange(0.002, 0.002 + 0.3 * x + 1e-9, 0.004)]
    rows += [(-0.004, 0.0, z, 0.002) for z in np.arange(0.002, 0.05, 0.004)]
    df = pd.DataFrame(rows, columns=["x", "y", "z", "radius"])
    with pytest.raises(UserError, match="right flank.*rises outward"):
        geometric_angle(df, n_half_planes=2)
    img = render_front_view(df, pixel_size_m=PIXEL)
    with pytest.raises(UserError, match="right flank.*rises outward"):
        measure_image_angle(img, floor_row=front_view_floor_row(img))
