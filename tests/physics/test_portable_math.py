"""DEMCAL_PORTABLE_MATH=1 gives a pile that does not depend on the CPU's vector extensions.

Measured 2026-12-21 on an AVX-512 EPYC (docs/measurements/2026-12-21-cpu-math): the tiny pile of
seed 102 stands at 42.08 deg with glibc's and numpy's default (FMA / AVX2) variants and at 38.48 deg
with those masked: the same seed is another packing on another CPU. On the portable path, masking
more (as an older CPU without AVX2/FMA, SSE4 or AVX-512 would) changes nothing, to the last bit; that
is what this test checks, in real YADE (two tiny piles, ~2 min on one core). On a CPU that itself
lacks AVX2/FMA the test cannot fail: both runs take the generic path anyway."""
from __future__ import annotations

import pytest

from demcal.config import load_config
from demcal.sim import yade_runner
from demcal.sim.repose_params import repose_params
from yade_helpers import requires_yade

pytestmark = [pytest.mark.yade, requires_yade]

# a CPU without AVX2/FMA, SSE4 or AVX-512: if the portable mode masked nothing, the first run would take
# this CPU's FMA path and the second not, and the piles would differ (as 42.08 vs 38.48 deg did)
OLDER_CPU = ("glibc.cpu.hwcaps=-AVX512F,-AVX512VL,-AVX512BW,-AVX512DQ,-AVX2,-FMA,-FMA4,-AVX,"
             "-SSE4_1,-SSE4_2,-SSSE3,-POPCNT,-BMI1,-BMI2")


def test_portable_pile_is_the_same_on_an_older_instruction_set(tmp_path, monkeypatch):
    params = repose_params(load_config(), "tiny", 102, {"X9": 0.5441351875, "X6": 0.04399872172})
    monkeypatch.setenv("DEMCAL_PORTABLE_MATH", "1")
    monkeypatch.delenv("GLIBC_TUNABLES", raising=False)
    a = yade_runner.run_script("repose.py", params, tmp_path / "here")
    monkeypatch.setenv("GLIBC_TUNABLES", OLDER_CPU)
    b = yade_runner.run_script("repose.py", params, tmp_path / "older")
    assert a["code"]["math"] == "portable"
    assert (tmp_path / "here" / "particles.csv").read_bytes() == (tmp_path / "older" / "particles.csv").read_bytes()
    assert a["n_particles"] == b["n_particles"]
