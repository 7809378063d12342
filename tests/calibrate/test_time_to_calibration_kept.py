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


FAKE_SNAKEMAKE = '''#!{python}
"""Stands in for snakemake: records its arguments, waits (up to 60 s) until every repeat of the
call has started (a barrier: repeats run one after another would never all be there), then writes
the calibration.json a finished repeat leaves."""
import json, sys, time
from pathlib import Path
args = sys.argv[1:]
wd = Path(args[args.index("--directory") + 1])
(wd / "args.json").write_text(json.dumps(args))
(wd.parent / ("started-" + wd.name)).touch()
deadline = time.time() + 60
while len(list(wd.parent.glob("started-*"))) < {n} and time.time() < deadline:
    time.sleep(0.05)
if len(list(wd.parent.glob("started-*"))) < {n}:
    sys.exit("the other repeats never started")
(wd / "results" / "calibrated").mkdir(parents=True, exist_ok=True)
(wd / "results" / "calibrated" / "calibration.json").write_text(json.dumps({{"status": "calibrated", "dem_runs": 9}}))
'''


def use_fake_snakemake(tmp_path, monkeypatch, n: int) -> None:
    """The benchmark's Snakemake replaced by FAKE_SNAKEMAKE, waiting for n repeats to start."""
    fake = tmp_path / "snakemake"
    fake.write_text(FAKE_SNAKEMAKE.format(python=sys.executable, n=n))
    fake.chmod(0o755)
    monkeypatch.setattr(ttc, "SNAKEMAKE", fake)


def test_parallel_repeats_run_at_once_and_take_the_cluster_arguments(tmp_path, monkeypatch):
    use_fake_snakemake(tmp_path, monkeypatch, 3)
    out = tmp_path / "out"
    assert ttc.main(["--config", str(BASE), "--methods", "pb_bbd", "sequential", "--repeats", "2", "--no-keep",
                     "--out", str(out), "--parallel", "3",
                     "--snakemake-args", "--workflow-profile profiles/slurm --jobs 40"]) == 0
    rows = (out / "table.csv").read_text().splitlines()
    # all four finished (three at once, the barrier), in the methods' and repeats' order
    assert [r.split(",")[:3] for r in rows[1:]] == [["pb_bbd", "0", "calibrated"], ["pb_bbd", "1", "calibrated"],
                                                   ["sequential", "0", "calibrated"], ["sequential", "1", "calibrated"]]
    args = json.loads((out / "sequential-1" / "args.json").read_text())
    assert args[args.index("--workflow-profile") + 1] == "profiles/slurm" and "--jobs" in args
    assert not any(a.startswith("-j") and a != "--jobs" for a in args)  # the cluster's arguments replace -j
    # the search's batch is still --jobs' (2): the same study config as on 2 cores
    assert "batch: 2" in (out / "sequential-1" / "study.yaml").read_text()


def test_a_local_repeat_runs_with_the_jobs_option(tmp_path, monkeypatch):
    use_fake_snakemake(tmp_path, monkeypatch, 1)
    out = tmp_path / "out"
    assert ttc.main(["--config", str(BASE), "--methods", "pb_bbd", "--repeats", "2", "--no-keep", "--out", str(out)]) == 0
    args = json.loads((out / "pb_bbd-1" / "args.json").read_text())
    assert "-j2" in args


def test_the_table_says_which_targets_are_met_and_by_how_much(tmp_path):
    rows = [{"method": m, "repeat": r, "status": "calibrated", "dem_runs": runs, "cpu_s": cpu}
            for m, r, runs, cpu in [("sequential", 0, 40, 2000), ("sequential", 1, 60, 3000), ("pb_bbd", 0, 45, 2000),
                                    ("multifidelity", 0, 30, 1000), ("sequential_expensive", 0, 30, 4000)]]
    text = ttc.table(rows, tmp_path)
    assert "sequential in <= 25 DEM runs: median 50 (sequential, 2 repeat(s)): missed by 25 runs (2.00 x)" in text
    assert "sequential in <= 50% of pb_bbd's CPU s: 1.25 of it" in text and "missed by 2.50 x" in text
    assert "multifidelity in <= 40% of sequential_expensive's CPU s: 0.25 of it" in text and text.rstrip().endswith("met")
    only = ttc.table([r for r in rows if r["method"] == "pb_bbd"], tmp_path)
    assert "no pair of methods" in only


def test_cheap_runs_count_runs_not_the_yade_output_beside_them(tmp_path):
    wd = tmp_path / "multifidelity-0"
    (wd / "results" / "calibrated").mkdir(parents=True)
    (wd / "results" / "calibrated" / "calibration.json").write_text(json.dumps({"status": "calibrated", "dem_runs": 3}))
    for seed in (7001, 7002):
        run = wd / "results" / "sequential" / "cheap" / "0" / str(seed)
        (run / "yade").mkdir(parents=True)
        (run / "result.json").write_text(json.dumps({"simulation": {"cpu_time_s": 10.0}, "wall_time_s": 11.0}))
        (run / "yade" / "result.json").write_text(json.dumps({"angle_deg": 30.0}))  # YADE's raw output
    got = ttc.row("multifidelity", 0, wd)
    assert got["cheap_runs"] == 2 and got["cpu_s"] == 20
