"""A cached run is reused only when the same simulation code made it (no YADE).

A run's parameters do not name the code that made it; on 2026-12-16 piles made before a change of
the fill code (5699602) were reused after it at the same parameters and seed, and the signatures
mixed packings of two code versions (docs/mechanisms.md). result.json now records the fingerprint
of yade_scripts/, and demcal.diagnose.simulate.cached compares it."""
import json
import shutil

import pytest

from demcal.diagnose import simulate
from demcal.errors import UserError
from demcal.sim import yade_runner
from demcal.paths import YADE_SCRIPTS


def _run(folder, params, code):
    folder.mkdir(parents=True)
    sim = {} if code is None else {"code": code}
    (folder / "result.json").write_text(json.dumps({"parameters": params, "simulation": sim}))
    return folder


def test_same_code_reused_other_code_refused(tmp_path):
    params = {"seed": 101, "profile": "tiny", "factor_levels": {"X9": 0.5}}
    now = yade_runner.code_identity()
    assert simulate.cached(_run(tmp_path / "same", params, now), params) is True
    for name, code in (("other", {**now, "yade_scripts": "0123456789ab"}), ("other_math", {**now, "math": "portable"}),
                       ("unrecorded", None)):
        with pytest.raises(UserError) as err:
            simulate.cached(_run(tmp_path / name, params, code), params)
        assert f"{tmp_path / name}: holds a run made by other simulation code or math path" in str(err.value)
        assert f"now {now}" in str(err.value)
    assert simulate.cached(tmp_path / "absent", params) is False


def test_fingerprint_follows_the_scripts(tmp_path):
    """An edit anywhere under yade_scripts/ changes it; byte-identical copies give the same one."""
    copy = tmp_path / "yade_scripts"
    shutil.copytree(YADE_SCRIPTS, copy, ignore=shutil.ignore_patterns("__pycache__"))
    first = yade_runner.scripts_fingerprint(copy)
    assert first == yade_runner.scripts_fingerprint(copy)
    assert yade_runner.scripts_fingerprint() == first  # the path of the tree is not hashed, only its content
    module = copy / "demcal_yade" / "packing.py"
    module.write_text(module.read_text() + "\n# an edit\n")
    assert yade_runner.scripts_fingerprint(copy) != first


def test_portable_math_masks_the_cpu_variants(monkeypatch):
    """DEMCAL_PORTABLE_MATH=1 puts the masks into the YADE process' environment and names the path."""
    monkeypatch.setenv("DEMCAL_PORTABLE_MATH", "1")
    monkeypatch.setenv("GLIBC_TUNABLES", "glibc.malloc.check=0")
    monkeypatch.setattr(yade_runner, "yade_pythonpath", lambda: "/nowhere")
    env = yade_runner.yade_env()
    assert env["GLIBC_TUNABLES"] == "glibc.malloc.check=0:" + yade_runner.PORTABLE_GLIBC
    assert env["NPY_DISABLE_CPU_FEATURES"] == yade_runner.PORTABLE_NUMPY
    assert yade_runner.code_identity()["math"] == "portable"
    monkeypatch.setenv("DEMCAL_PORTABLE_MATH", "0")
    assert "NPY_DISABLE_CPU_FEATURES" not in yade_runner.yade_env()
    assert yade_runner.code_identity()["math"] != "portable"
