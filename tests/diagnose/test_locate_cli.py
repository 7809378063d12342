"""`demcal locate --runs` end to end on synthetic run folders and recordings (no YADE), and its
refusals of bad input, each before any simulation."""
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from demcal.cli import main
from demcal.diagnose.simulated import pile_photo
from demcal.imaging.pile_image import write_png
from tests.diagnose import synthetic as syn
from tests.diagnose.run_folders import cone, write_bending_run, write_repose_run

PX = 0.0004  # m per pixel of the recorded photos


def recordings(folder, *, photo_deg=37.0, angles=(37.2, 36.6, 37.5)):
    """Three photos of rendered cones, angle repeats, two compression and two bending curves."""
    folder.mkdir(parents=True)
    photos = []
    for i in range(3):
        img = pile_photo(cone(photo_deg, 50 + i), PX)
        write_png(folder / f"pile_{i}.png", img)
        photos.append({"file": f"pile_{i}.png", "mm_per_px": PX * 1e3, "floor_row": img.shape[0] - 1})
    rng = np.random.default_rng(7)
    comp, bend = [], []
    for i in range(2):
        c = syn.compression(rng, n=120)
        pd.DataFrame({"time_s": c.time_s, "displacement_m": c.displacement_m, "force_N": c.force_N,
                      "phase": c.phase}).to_csv(folder / f"compression_{i}.csv", index=False)
        b = syn.bending(rng)
        pd.DataFrame({"displacement_m": b.displacement_m, "stress_Pa": b.stress_Pa}).to_csv(
            folder / f"bending_{i}.csv", index=False)
        comp.append(f"compression_{i}.csv")
        bend.append(f"bending_{i}.csv")
    (folder / "recordings.yaml").write_text(yaml.safe_dump({
        "pile": {"photos": photos, "angle_deg": {"repeats": list(angles)}},
        "compression": {"curves": comp}, "bending": {"curves": bend, "strength_Pa": 51000.0}}))
    return folder


def sim_runs(tmp_path, n=3, angles=(37.1, 36.8, 37.4)):
    rep = [write_repose_run(tmp_path / f"repose_{s}", seed=s, angle_deg=angles[s - 1]) for s in range(1, n + 1)]
    ben = [write_bending_run(tmp_path / f"bending_{s}", seed=s) for s in range(1, n + 1)]
    return [str(p) for p in rep + ben]


def test_locate_runs_writes_rows_summary_and_figures(tmp_path, capsys):
    rec = recordings(tmp_path / "rec", angles=(44.5, 45.2, 45.8))  # the lab pile stands 8 deg steeper
    out = tmp_path / "out"
    assert main(["locate", "--recordings", str(rec), "--out", str(out), "--runs", *sim_runs(tmp_path)]) == 0
    located = json.loads((out / "located.json").read_text())
    rows = located["rows"]
    tests = {(r["test"], r["segment"]) for r in rows}
    assert {("pile", "crest"), ("pile", "repose angle"), ("compression", "force decay during the hold"),
            ("bending", "post-peak softening")} <= tests
    assert ("bending", "strength") not in tests  # the curves' peak is that test
    assert any("strength_Pa" in s for s in located["not_compared"])
    assert "compression runs are at profile tiny" in located["cautions"][0]  # scaled newtons said so
    for r in rows:
        assert {"test", "segment", "test_kind", "statistic", "p_value", "p_adjusted", "flagged", "direction"} <= set(r)
    angle = next(r for r in rows if r["segment"] == "repose angle")
    assert angle["flagged"] and angle["direction"] == "higher"
    assert angle["rec_mean"] == pytest.approx(45.1667) and angle["sim_mean"] == pytest.approx(37.1)
    text = (out / "summary.txt").read_text()
    assert "pile, repose angle: the recording is higher than the simulation" in text
    csv = pd.read_csv(out / "located.csv")
    assert len(csv) == len(rows) and list(csv.columns[:8]) == ["test", "segment", "test_kind", "statistic",
                                                                "p_value", "p_adjusted", "flagged", "direction"]
    for fig in ("pile.png", "curves.png"):
        assert (out / fig).stat().st_size > 10_000
    err = capsys.readouterr().err
    assert "reading recordings" in err and "testing" in err


def test_locate_pile_only_runs_leave_bending_out(tmp_path):
    rec = recordings(tmp_path / "rec")
    runs = [p for p in sim_runs(tmp_path) if "repose" in p]
    out = tmp_path / "out"
    assert main(["locate", "--recordings", str(rec), "--out", str(out), "--runs", *runs]) == 0
    located = json.loads((out / "located.json").read_text())
    assert {r["test"] for r in located["rows"]} == {"pile"}
    assert "compression/bending: no simulated bending run given" in located["not_compared"]


@pytest.fixture()
def rec_angle(tmp_path):
    (tmp_path / "rec").mkdir()
    (tmp_path / "rec" / "recordings.yaml").write_text("pile:\n  angle_deg: {mean: 37.36, n: 5}\n")
    return str(tmp_path / "rec")


def refused(argv, capsys):
    assert main(argv) == 2
    return capsys.readouterr().err


def test_missing_recordings_folder(tmp_path, capsys):
    err = refused(["locate", "--recordings", str(tmp_path / "nope"), "--out", str(tmp_path / "o"),
                   "--runs", str(tmp_path)], capsys)
    assert "nope/recordings.yaml: not found" in err


def test_missing_run_folder(tmp_path, rec_angle, capsys):
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"),
                   "--runs", str(tmp_path / "gone")], capsys)
    assert f"--runs {tmp_path / 'gone'}: not a folder" in err


def test_no_runs(tmp_path, rec_angle, capsys):
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o")], capsys)
    assert "give the simulated side: --runs RUN_DIR" in err


def test_only_bending_runs_for_a_pile_recording(tmp_path, rec_angle, capsys):
    runs = [str(write_bending_run(tmp_path / f"b{s}", seed=s)) for s in (1, 2)]
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"), "--runs", *runs], capsys)
    assert "no simulated run of the kind these recordings need (repose)" in err


def test_one_seed_is_not_noise(tmp_path, rec_angle, capsys):
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"),
                   "--runs", str(write_repose_run(tmp_path / "r1", seed=1))], capsys)
    assert "1 simulated repose run given; the seed noise needs at least 2" in err


def test_folder_that_is_neither_repose_nor_bending(tmp_path, rec_angle, capsys):
    (tmp_path / "odd").mkdir()
    (tmp_path / "odd" / "result.json").write_text("{}")
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"),
                   "--runs", str(write_repose_run(tmp_path / "r1", seed=1)), str(tmp_path / "odd")], capsys)
    assert f"--runs {tmp_path / 'odd'}: neither a repose run" in err
    assert not (tmp_path / "o").exists()


def test_runs_and_config_exclude_each_other(tmp_path, rec_angle, capsys):
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"), "--runs", str(tmp_path),
                   "--seeds", "3"], capsys)
    assert "--runs and --seeds exclude each other" in err


def test_cache_with_other_parameters_refused_before_simulating(tmp_path, rec_angle, capsys):
    """A cache folder holding a run at other settings is refused while planning (no YADE started)."""
    cache = tmp_path / "cache"
    write_repose_run(cache / "repose" / "seed_101", seed=101)  # parameters unlike the config's
    err = refused(["locate", "--recordings", rec_angle, "--out", str(tmp_path / "o"), "--config",
                   "config/config.yaml", "--profile", "tiny", "--seeds", "2", "--runs-cache", str(cache)], capsys)
    assert f"{cache / 'repose' / 'seed_101'}: holds a run with other parameters" in err
