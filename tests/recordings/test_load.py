"""recordings.yaml: a good folder loads; every malformed case is refused naming the file and field."""
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml

from demcal.errors import UserError
from demcal.recordings import load_recordings
from tests.imaging.synthetic import BG, trapezoid_image

REPO = Path(__file__).resolve().parents[2]


def write_compression(path, n=30, mark_phase=True, **override):
    t = np.arange(n, dtype=float)
    d = np.concatenate([np.linspace(0, 0.03, n // 3), np.full(n // 3, 0.03), np.linspace(0.0299, 0.026, n - 2 * (n // 3))])
    f = np.concatenate([np.linspace(0, 20000, n // 3), np.linspace(20000, 19000, n // 3),
                        np.linspace(18000, 0, n - 2 * (n // 3))])
    cols = {"time_s": t, "displacement_m": d, "force_N": f}
    if mark_phase:
        cols["phase"] = ["press"] * (n // 3) + ["hold"] * (n // 3) + ["unload"] * (n - 2 * (n // 3))
    cols.update(override)
    lines = [",".join(cols)] + [",".join(str(cols[c][i]) for c in cols) for i in range(n)]
    path.write_text("\n".join(lines) + "\n")


def write_bending(path, d=None, s=None):
    d = np.linspace(0, 0.008, 20) if d is None else np.asarray(d, float)
    s = 51000 * np.sin(np.pi * d / d.max()) if s is None else np.asarray(s, float)
    path.write_text("displacement_m,stress_Pa\n" + "\n".join(f"{a},{b}" for a, b in zip(d, s)) + "\n")


def make_folder(tmp_path, **changes):
    """A complete good folder; changes replace top-level sections of recordings.yaml."""
    cv2.imwrite(str(tmp_path / "pile_1.png"), trapezoid_image(37.0, 37.0, seed=1))
    cv2.imwrite(str(tmp_path / "pile_2.jpg"), trapezoid_image(36.0, 38.0, seed=2))
    write_compression(tmp_path / "comp_1.csv")
    write_bending(tmp_path / "bend_1.csv")
    doc = {
        "source": "test lab",
        "pile": {"photos": [{"file": "pile_1.png", "mm_per_px": 0.25},
                            {"file": "pile_2.jpg", "reference": {"length_mm": 100, "from_px": [100, 650], "to_px": [500, 650]}}],
                 "angle_deg": {"repeats": [37.1, 37.5, 37.3]}},
        "compression": {"settings": {"ram_speed_m_s": 0.0016667, "max_force_N": 20000, "hold_time_s": 60},
                        "curves": ["comp_1.csv"]},
        "bending": {"strength_Pa": {"mean": 51009, "n": 3, "sd": 1200}, "curves": [{"file": "bend_1.csv"}]},
        "scalars": {"bulk_density_kg_m3": {"repeats": [410, 425]}, "mat_thickness_after_springback_m": 0.021},
    }
    doc.update(changes)
    (tmp_path / "recordings.yaml").write_text(yaml.safe_dump(doc))
    return tmp_path


def test_good_folder_loads(tmp_path):
    rec = load_recordings(make_folder(tmp_path))
    assert len(rec.photos) == 2
    assert rec.photos[0].pixel_size_m == pytest.approx(0.25e-3)
    assert rec.photos[1].pixel_size_m == pytest.approx(0.25e-3) and rec.photos[1].scale_from == "reference"
    prof = rec.photos[0].profile
    assert prof.angle_deg == pytest.approx(37.0, abs=0.5)
    assert prof.pile_height_m == pytest.approx(300 * 0.25e-3, abs=6 * 0.25e-3)
    assert (prof.r_m < 0).any() and (prof.r_m > 0).any()  # both flanks
    assert rec.angle_deg.n == 3 and rec.angle_deg.mean == pytest.approx(37.3)
    assert rec.compression_curves[0].phase_source == "column"
    assert rec.bending_strength_Pa.mean == 51009 and rec.bending_curves[0].peak_Pa > 50000
    assert rec.scalars["mat_thickness_after_springback_m"].n == 1


def test_paper_folder_holds_what_the_paper_prints():
    rec = load_recordings(REPO / "recordings" / "paper")
    assert rec.angle_deg.mean == 37.36 and rec.angle_deg.n == 5
    assert rec.angle_deg.repeats is None and rec.angle_deg.sd is None  # repeats not printed
    assert rec.bending_strength_Pa.mean == 51009
    assert rec.compression_settings == {"ram_speed_m_s": 0.0016667, "max_force_N": 20000, "hold_time_s": 60}
    assert not rec.photos and not rec.compression_curves and not rec.bending_curves  # none printed


def test_phases_inferred_from_displacement(tmp_path):
    write_compression(tmp_path / "c.csv", mark_phase=False)
    from demcal.recordings.curves import load_compression_curve
    c = load_compression_curve(tmp_path / "c.csv")
    assert c.phase_source == "inferred"
    assert list(c.phase[:10]) == ["press"] * 9 + ["hold"]  # the 10th point reaches the top
    assert c.phase[-1] == "unload" and (c.phase == "hold").sum() == 11


def refused(folder, *fragments):
    with pytest.raises(UserError) as exc:
        load_recordings(folder)
    msg = str(exc.value)
    for f in fragments:
        assert f in msg, msg
    return msg


def test_unreadable_image(tmp_path):
    folder = make_folder(tmp_path)
    (folder / "pile_1.png").write_text("not a picture")
    refused(folder, "recordings.yaml", "pile.photos[0].file", "pile_1.png", "cannot read")


def test_no_pile_in_image(tmp_path):
    folder = make_folder(tmp_path)
    img = np.full((400, 600), BG, np.uint8)
    cv2.circle(img, (300, 380), 3, 40, -1)
    cv2.imwrite(str(folder / "pile_1.png"), img)
    refused(folder, "pile.photos[0].file", "pile_1.png", "no pile found")


def test_missing_mm_per_px(tmp_path):
    folder = make_folder(tmp_path, pile={"photos": [{"file": "pile_1.png"}]})
    refused(folder, "recordings.yaml", "pile.photos[0].mm_per_px", "missing")


def test_bad_reference_length(tmp_path):
    folder = make_folder(tmp_path, pile={"photos": [{"file": "pile_1.png", "reference": {"length_mm": 100, "from_px": [1, 2]}}]})
    refused(folder, "pile.photos[0].reference.to_px")


def test_missing_column(tmp_path):
    folder = make_folder(tmp_path)
    (folder / "bend_1.csv").write_text("displacement_mm,stress_Pa\n" + "1,2\n" * 10)
    refused(folder, "bending.curves[0]", "bend_1.csv", "missing column 'displacement_m'")


def test_wrong_column(tmp_path):
    folder = make_folder(tmp_path)
    text = (folder / "comp_1.csv").read_text().replace("force_N", "force_kN")
    (folder / "comp_1.csv").write_text(text)
    refused(folder, "compression.curves[0]", "comp_1.csv", "'force_N'")


def test_non_monotonic_bending_displacement(tmp_path):
    folder = make_folder(tmp_path)
    write_bending(folder / "bend_1.csv", d=[0, 0.001, 0.002, 0.0015, 0.003, 0.004], s=[0, 1, 2, 3, 2, 1])
    refused(folder, "bend_1.csv", "column 'displacement_m' decreases at data row 4")


def test_non_monotonic_press_phase(tmp_path):
    folder = make_folder(tmp_path)
    d = np.concatenate([np.linspace(0, 0.03, 10), np.full(10, 0.03), np.linspace(0.0299, 0.026, 10)])
    d[4] = 0.001  # the ram jumps back while pressing
    write_compression(folder / "comp_1.csv", displacement_m=d)
    refused(folder, "comp_1.csv", "'displacement_m' decreases", "press phase")


def test_nan_in_curve(tmp_path):
    folder = make_folder(tmp_path)
    write_bending(folder / "bend_1.csv", s=[0, 1, float("nan"), 3, 2, 1, 0], d=np.linspace(0, 0.006, 7))
    refused(folder, "bend_1.csv", "column 'stress_Pa'", "NaN", "data row 3")


def test_curve_with_three_points(tmp_path):
    folder = make_folder(tmp_path)
    write_bending(folder / "bend_1.csv", d=[0, 0.001, 0.002], s=[0, 5, 2])
    refused(folder, "bending.curves[0]", "bend_1.csv", "3 data rows", "at least 5")


def test_unknown_key(tmp_path):
    folder = make_folder(tmp_path, pile={"fotos": ["pile_1.png"]})
    refused(folder, "recordings.yaml", "unknown key 'pile.fotos'")
    folder = make_folder(tmp_path, tempreature_C=20)
    refused(folder, "unknown key 'tempreature_C'")


def test_scalar_without_si_unit(tmp_path):
    folder = make_folder(tmp_path, scalars={"mat_thickness_mm": 21})
    refused(folder, "scalars.mat_thickness_mm", "SI unit")


def test_nan_scalar(tmp_path):
    folder = make_folder(tmp_path, scalars={"bulk_density_kg_m3": float("nan")})
    refused(folder, "scalars.bulk_density_kg_m3", "NaN")


def test_phase_out_of_order(tmp_path):
    folder = make_folder(tmp_path)
    ph = ["press"] * 10 + ["hold"] * 5 + ["press"] * 5 + ["unload"] * 10
    write_compression(folder / "comp_1.csv", phase=ph)
    refused(folder, "comp_1.csv", "column 'phase' goes back")
