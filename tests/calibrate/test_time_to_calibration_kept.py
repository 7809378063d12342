"""benchmarks/time_to_calibration.py keeps every finished repeat (its row, study config hash and
small records) so a session on a bare machine does not pay an hour of runs again; a kept row is
used only for the same merged study config. No YADE: the workdir is written by hand."""
from __future__ import annotations

import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
import time_to_calibration as ttc  # noqa: E402

BASE = ROOT / "config" / "tiny.yaml"


def test_the_config_hash_follows_the_repeat_and_method_and_nothing_else():
    h = lambda m, r: ttc.config_hash(ttc.repeat_config(BASE, m, r, 2))  # noqa: E731
    assert h("sequential", 0) == h("sequential", 0)
    assert len({h("sequential", 0), h("sequential", 1), h("pb_bbd", 0)}) == 3


def test_a_kept_repeat_is_read_back_only_for_its_own_config(tmp_path):
    wd = tmp_path / "out" / "sequential-0"
    (wd / "results" / "calibrated").mkdir(parents=True)
    (wd / "results" / "refine" / "decisions").mkdir(parents=True)
    (wd / "study.yaml").write_text("extends: config/tiny.yaml\n")
    (wd / "results" / "calibrated" / "calibration.json").write_text(json.dumps({"status": "calibrated", "dem_runs": 17}))
    (wd / "results" / "refine" / "decisions" / "0.json").write_text("{}")
    got = ttc.row("sequential", 0, wd)
    kept = tmp_path / "kept"
    ttc.keep_repeat(kept, wd, got, "abc", "0123abc")
    assert (kept / "sequential-0" / "results" / "refine" / "decisions" / "0.json").is_file()
    assert (kept / "sequential-0" / "results" / "calibrated" / "calibration.json").is_file()
    assert ttc.kept_row(kept, "sequential", 0, "abc") == json.loads(json.dumps(got))
    assert ttc.kept_row(kept, "sequential", 0, "other") is None  # another config: run again
    assert ttc.kept_row(kept, "sequential", 1, "abc") is None
