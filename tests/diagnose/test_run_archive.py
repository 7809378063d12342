"""`demcal cache pack|unpack` (demcal.diagnose.run_archive), no YADE: a cache of run folders packed
to what a diagnosis reads back, unpacked into an empty cache where the loaders and the cache check
accept it; nothing overwritten; runs of other simulation code left out."""
import json
import subprocess
import tarfile
from pathlib import Path

import pytest

from demcal.cli import main
from demcal.diagnose import run_archive, simulate, simulated
from demcal.sim import yade_runner
from tests.diagnose.run_folders import params, write_bending_run, write_repose_run

ROOT = Path(__file__).resolve().parents[2]


def _cache(tmp_path):
    cache = tmp_path / "cache"
    pile = write_repose_run(cache / "runs" / "repose" / "off-abc" / "repose" / "seed_101", seed=101)
    mat = write_bending_run(cache / "runs" / "bending" / "off-def" / "bending" / "seed_101", seed=101)
    (pile / "pile.png").write_bytes(b"not kept")
    (pile / "yade" / "log.txt").write_text("not kept")
    (mat / "yade" / "result.json").write_text("{}")  # YADE's own result: not a run folder
    old = write_repose_run(cache / "runs" / "repose" / "old-0" / "repose" / "seed_102", seed=102)
    r = json.loads((old / "result.json").read_text())
    del r["simulation"]  # made before runs named their code
    (old / "result.json").write_text(json.dumps(r))
    return cache, pile, mat


def test_pack_unpack_round_trip(tmp_path):
    cache, pile, mat = _cache(tmp_path)
    archive = tmp_path / "archives"
    assert main(["cache", "pack", "--cache", str(cache), "--out", str(archive), "--note", "test"]) == 0
    files = sorted(p.name for p in archive.iterdir())
    assert files == ["manifest.json", "runs__bending__off-def__bending.tar.xz", "runs__repose__off-abc__repose.tar.xz"]
    names = [n for f in archive.glob("*.tar.xz") for n in tarfile.open(f).getnames()]
    assert "runs/repose/off-abc/repose/seed_101/yade/particles.csv" in names
    assert not [n for n in names if n.endswith(("pile.png", "log.txt"))]
    assert not [n for n in names if "seed_102" in n]  # its code is not known: left out
    first = {f.name: f.read_bytes() for f in archive.glob("*.tar.xz")}
    run_archive.pack(cache, archive, note="test")
    assert first == {f.name: f.read_bytes() for f in archive.glob("*.tar.xz")}  # same runs, same bytes
    fresh = tmp_path / "fresh"
    counts = run_archive.unpack(archive, fresh, log=lambda m: None)
    assert counts == {"added": 2, "kept": 0, "other_code": 0}
    rel = pile.relative_to(cache)
    assert simulate.cached(fresh / rel, params(101)) is True
    a, b = simulated.load_repose_run(pile), simulated.load_repose_run(fresh / rel)
    assert a.angle_deg == b.angle_deg and a.profile.h_m.tolist() == b.profile.h_m.tolist()
    m = simulated.load_bending_run(fresh / mat.relative_to(cache))
    assert m.compression.force_N.tolist() == simulated.load_bending_run(mat).compression.force_N.tolist()
    assert m.bending.stress_Pa.tolist() == simulated.load_bending_run(mat).bending.stress_Pa.tolist()
    assert run_archive.unpack(archive, fresh, log=lambda m: None) == {"added": 0, "kept": 2, "other_code": 0}


def test_runs_of_other_code_left_out(tmp_path, monkeypatch):
    cache, *_ = _cache(tmp_path)
    archive = tmp_path / "archives"
    run_archive.pack(cache, archive)
    monkeypatch.setattr(yade_runner, "math_path", lambda: "another math path")
    assert run_archive.unpack(archive, tmp_path / "fresh", log=lambda m: None) == {
        "added": 0, "kept": 0, "other_code": 2}
    assert not (tmp_path / "fresh").exists() or not any((tmp_path / "fresh").rglob("result.json"))


@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="needs the git checkout")
def test_unrecorded_runs_stamped_with_the_named_commit(tmp_path):
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "yade_scripts"],
                           capture_output=True, text=True).stdout
    if dirty:
        pytest.skip("yade_scripts has uncommitted edits: HEAD's fingerprint is not today's")
    cache, *_ = _cache(tmp_path)
    archive = tmp_path / "archives"
    manifest = run_archive.pack(cache, archive, code_commit="HEAD", repo=ROOT)
    assert manifest["runs"] == 3 and manifest["left_out_unrecorded_code"] == []
    assert manifest["code"] == {json.dumps(yade_runner.code_identity(), sort_keys=True): 3}
    assert run_archive.unpack(archive, tmp_path / "fresh", log=lambda m: None)["added"] == 3


@pytest.mark.skipif(not (ROOT / ".git").exists(), reason="needs the git checkout")
def test_stamp_in_place_makes_old_runs_reusable(tmp_path):
    if subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "yade_scripts"],
                      capture_output=True, text=True).stdout:
        pytest.skip("yade_scripts has uncommitted edits")
    cache, *_ = _cache(tmp_path)
    old = cache / "runs" / "repose" / "old-0" / "repose" / "seed_102"
    with pytest.raises(Exception, match="not recorded"):
        simulate.cached(old, params(102))
    assert run_archive.stamp(cache, "HEAD", repo=ROOT) == 1  # only the run without a code identity
    assert simulate.cached(old, params(102)) is True


def test_bad_archive_named(tmp_path, capsys):
    assert main(["cache", "unpack", str(tmp_path), "--cache", str(tmp_path / "c")]) == 2
    assert f"{tmp_path}: not a run archive folder" in capsys.readouterr().err
    (tmp_path / "manifest.json").write_text("{}")
    bad = tmp_path / "x.tar.xz"
    bad.write_text("not an archive")
    assert main(["cache", "unpack", str(tmp_path), "--cache", str(tmp_path / "c")]) == 2
    assert f"{bad}: not a run archive" in capsys.readouterr().err


def test_bending_curve_cut_to_what_is_read(tmp_path):
    """The packed bending.csv keeps the displacement and stress text exactly, nothing else."""
    cache, _, mat = _cache(tmp_path)
    run_archive.pack(cache, tmp_path / "a")
    run_archive.unpack(tmp_path / "a", tmp_path / "fresh", log=lambda m: None)
    back = (tmp_path / "fresh" / mat.relative_to(cache) / "bending.csv").read_text().splitlines()
    orig = (mat / "bending.csv").read_text().splitlines()
    assert back[0] == "displacement_m,stress_Pa"
    cols = orig[0].split(",")
    assert back[1:] == [",".join(r.split(",")[cols.index(c)] for c in ("displacement_m", "stress_Pa"))
                        for r in orig[1:]]
