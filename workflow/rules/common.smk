# Config loading and validation, and the helpers the rules use to build the DAG.
import sys
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from demcal.config import deep_merge, resolve_extends
from demcal.config.checks import check_consistency
from demcal.config.fingerprint import bending_physics_hash, physics_hash, text_hash
from demcal.design.factors import pb_factor_names, selected_factors
from demcal.design.run_table import bbd_design, pb_design, row_of, stage_digest
from demcal.errors import UserError
from demcal.files import write_if_changed
from demcal.paths import DEFAULT_CONFIG, SCHEMA, YADE_SCRIPTS, from_root

# `--configfile FILE` replaces the default study (a file with `extends:` builds on another one);
# without either the Snakefile reads config/config.yaml.
if not config.get("study") and "extends" not in config:
    _base = yaml.safe_load(DEFAULT_CONFIG.read_text())
    for _k, _v in deep_merge(_base, dict(config)).items():
        config[_k] = _v
try:
    _merged = resolve_extends(dict(config), Path(workflow.basedir))
except UserError as exc:
    raise WorkflowError(f"config error: {exc}")
config.clear()
config.update(_merged)

# 1. the JSON schema (types, unknown keys, ranges; fills defaults), 2. cross-field checks.
validate(config, str(SCHEMA))
try:
    check_consistency(config, "config")
except UserError as exc:
    raise WorkflowError(f"config error: {exc}")

PROFILE = config["profile"]
MEASURE = config["study"]["measure"]
RESPONSE = config["study"]["response"]
PHYSICS = physics_hash(config, PROFILE)
DEMCAL = f"{sys.executable} -m demcal.cli"
# what a simulation runs inside YADE, per test: an edit of it reruns that test's simulations
# (and only those: a change of bending.py leaves every finished repose run standing)
_YADE_LIBRARY = sorted(str(p) for p in (YADE_SCRIPTS / "demcal_yade").rglob("*.py"))
YADE_CODE = {test: [str(YADE_SCRIPTS / f"{test}.py")] + _YADE_LIBRARY for test in ("repose", "bending")}

# The effective config (defaults filled, `extends` resolved) that every simulation reads.
# Content-addressed (its hash is in the name), so another snakemake call in this folder with
# another config (even a dry run) writes its own file and never changes what running or queued
# jobs read. Not a rule input (the physics hash in params is the rerun trigger), so a new target
# or drop list does not rerun a single simulation.
_study_yaml = yaml.safe_dump(config, sort_keys=False)
STUDY_CONFIG = write_if_changed(
    Path("results/config") / f"study_config-{text_hash(_study_yaml)}.yaml", _study_yaml)

# calibration.method: `pb_bbd` (the paper's path: PB -> BBD -> optimum -> verification) or
# `sequential` (workflow/rules/sequential.smk); both hand a setting to the refine stage.
SEQUENTIAL = config["calibration"]["method"] == "sequential"
# the calibration settings a decision depends on (rule params, so rerun triggers): all but the
# posterior's, which only the posterior rules read; adding a second response to a finished search
# must not rerun its decisions and runs
CALIBRATION_DECISIONS = {k: v for k, v in config["calibration"].items() if k != "posterior"}
# the factor table (low/high of the calibrated factors) the refine stage moves in
CAL_FACTORS = "results/sequential/factors.csv" if SEQUENTIAL else "results/bbd/factors.csv"

PB_NAMES = pb_factor_names(config)
PB_DESIGN = pb_design(config)
PB_RUNS = list(PB_DESIGN["run"])


wildcard_constraints:
    run=r"\d+",
    seed=r"\d+",
    stage="pb|bbd|verify",


def bbd_names():
    """BBD factors: from the config, or (from_screening: true) from the screening checkpoint."""
    rs = config["response_surface"]
    if not rs["from_screening"]:
        return list(rs["factors"])
    sig = checkpoints.pb_analysis.get().output.significance
    return selected_factors(sig, config)


def bbd_design_now():
    return bbd_design(config, bbd_names())


def design_row(stage, run):
    """Seed and levels of one design run, as its setup rule writes them to design.csv: the run's
    rerun trigger (a changed row reruns that run only; design.csv itself is an ancient input)."""
    from demcal.design.run_table import stage_tables
    names = PB_NAMES if stage == "pb" else bbd_names()
    return row_of(stage_tables(config, stage, names)[1], run)


def bbd_results(wildcards):
    return expand("results/bbd/runs/{run}/result.json", run=list(bbd_design_now()["run"]))


VERIFY_SEEDS = [int(s) for s in config["verification"]["seeds"]]


def job_runtime_min(profile):
    """Time limit (minutes) of one simulation job at `profile`: config job_runtime_min, else 60."""
    return int((config.get("job_runtime_min") or {}).get(profile, 60))


# Bending verification (workflow/rules/bending.smk): switched by verification.bending.enabled.
BENDING_ON = bool(config["verification"]["bending"]["enabled"])
BENDING_SEEDS = [int(s) for s in config["verification"]["bending"]["seeds"]] if BENDING_ON else []
BENDING_PHYSICS = bending_physics_hash(config, PROFILE) if BENDING_ON else None
_curve = config.get("bending_test", {}).get("measured_curve_csv") if BENDING_ON else None
MEASURED_CURVE = str(from_root(_curve)) if _curve else None
# The mats are made at the final setting: the refine stage's (calibrated/levels.json) when it runs,
# else the optimum's. A refinement that moves the setting reruns the bending runs.
BENDING_LEVELS = ("results/calibrated/levels.json" if config["calibration"]["refine"]
                  else "results/optimum/optimum.json")
BENDING_SETTING = "the calibrated setting (refine stage)" if config["calibration"]["refine"] else "the optimum"
BENDING_TARGETS = ["results/bending/summary.json", "results/bending/curves.png",
                   "results/bending/mats.png"] if BENDING_ON else []
