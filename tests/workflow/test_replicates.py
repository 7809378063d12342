"""response_surface.replicates: the replicated Box-Behnken layout (seed blocks, common random
numbers), its run table and its blocked ANOVA; one replicate keeps the paper's layout."""
from __future__ import annotations

import copy
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from demcal.config import load_config
from demcal.design.run_table import collect_runs, stage_tables
from demcal.paths import CONFIG_DIR, ROOT
from demcal.stats.reanalysis import reanalyze

SNAKEMAKE = Path(sys.executable).parent / "snakemake"


def tiny(replicates):
    cfg = copy.deepcopy(load_config(CONFIG_DIR / "tiny.yaml"))
    cfg["response_surface"]["replicates"] = replicates
    return cfg


def test_one_replicate_is_the_paper_layout():
    _, d = stage_tables(tiny(1), "bbd", ["X6", "X9", "X10"])
    assert "block" not in d and len(d) == 14
    assert list(d["seed"]) == list(range(2001, 2015))  # run i, seed seed_base + i: finished runs stand


def test_replicates_are_seed_blocks():
    _, d = stage_tables(tiny(2), "bbd", ["X6", "X9", "X10"])
    assert len(d) == 28 and list(d["run"])[-1] == "28"
    for block, seed in ((1, 2001), (2, 2002)):
        rows = d[d["block"] == block]
        edge = rows[(rows[["X6", "X9", "X10"]] != 0).any(axis=1)]
        assert set(edge["seed"]) == {seed}            # every edge point of a replicate: one packing
        centre = rows[(rows[["X6", "X9", "X10"]] == 0).all(axis=1)]
        assert len(set(centre["seed"])) == 2          # its repeated centre points: their own seeds
    assert d["seed"].nunique() == 4
    assert d.groupby(["seed", "X6", "X9", "X10"]).size().max() == 1   # no two runs are the same run


def test_collected_replicates_give_a_blocked_anova(tmp_path):
    cfg = tiny(2)
    factors, design = stage_tables(cfg, "bbd", ["X6", "X9", "X10"])
    rng = np.random.default_rng(0)
    results = {}
    for _, row in design.iterrows():  # a response with a packing offset per block
        angle = 35 + 4 * row["X9"] + 2 * row["X10"] - 1.5 * row["X9"] ** 2 + 2.0 * (row["block"] == 2) \
            + rng.normal(0, 0.8)
        p = tmp_path / row["run"] / "result.json"
        p.parent.mkdir()
        p.write_text(json.dumps({"seed": int(row["seed"]), "angle_deg": angle, "factor_levels":
                                 {n: float(row[f"{n}_actual"]) for n in ("X6", "X9", "X10")}}))
        results[row["run"]] = p
    runs, _ = collect_runs(design, factors, results, "angle_deg", "repose_angle_deg")
    assert list(runs.columns)[:2] == ["run", "block"]
    runs.to_csv(tmp_path / "runs.csv", index=False)
    factors.to_csv(tmp_path / "factors.csv", index=False)
    res = reanalyze(bbd_runs=tmp_path / "runs.csv", bbd_factors=tmp_path / "factors.csv", out_dir=tmp_path / "o",
                    plots=False)
    a = res["full"].anova.set_index("source")
    assert a.loc["block", "df"] == 1 and a.loc["block", "sum_sq"] > 20   # the 2-deg packing offset
    assert a.loc["pure_error", "df"] == 28 - 13 - 1                      # 13 distinct points, 2 blocks
    models = json.loads((tmp_path / "o" / "bbd_models.json").read_text())
    assert models["full"]["n_blocks"] == 2 and models["full"]["pure_error_df"] == 14
    assert abs(models["full"]["coefficients"]["X9"] - 4.0) < 0.5


def test_replicated_study_dry_run(tmp_path):
    import yaml
    cfgfile = tmp_path / "rep.yaml"
    cfgfile.write_text(yaml.safe_dump({"extends": "config/tiny.yaml", "response_surface": {"replicates": 2}}))
    res = subprocess.run([str(SNAKEMAKE), "-n", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                          "--configfile", str(cfgfile)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    stats = res.stdout.split("Job stats:")[1].split("\n\n")[0]
    assert re.search(r"bbd_run\s+28\b", stats) and re.search(r"pb_run\s+8\b", stats), stats
