# Config loading and validation, and the helpers the rules use to build the DAG.
import sys
from pathlib import Path

import yaml
from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from demcal.errors import UserError
from demcal import workflow_design as wd
from demcal.config_checks import check_consistency

ROOT = Path(workflow.basedir)

# `--configfile FILE` replaces the default study (a file with `extends:` builds on another one);
# without either the Snakefile reads config/config.yaml.
if not config.get("study") and "extends" not in config:
    _base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for _k, _v in wd.deep_merge(_base, dict(config)).items():
        config[_k] = _v
try:
    _merged = wd.resolve_extends(dict(config), ROOT)
except UserError as exc:
    raise WorkflowError(f"config error: {exc}")
config.clear()
config.update(_merged)

# 1. the JSON schema (types, unknown keys, ranges; fills defaults), 2. cross-field checks.
validate(config, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))
try:
    check_consistency(config, "config")
except UserError as exc:
    raise WorkflowError(f"config error: {exc}")

PROFILE = config["profile"]
MEASURE = config["study"]["measure"]
RESPONSE = config["study"]["response"]
PHYSICS = wd.physics_hash(config, PROFILE)
DEMCAL = f"{sys.executable} -m demcal.cli"
REPOSE_SCRIPT = str(ROOT / "yade_scripts" / "repose.py")
YADE_SOURCES = sorted(str(p) for p in (ROOT / "yade_scripts").rglob("*.py"))

# The effective config (defaults filled, `extends` resolved) that every `demcal repose` reads.
# Content-addressed (its hash is in the name), so another snakemake call in this folder with
# another config (even a dry run) writes its own file and never changes what running or queued
# jobs read. Not a rule input (the physics hash in params is the rerun trigger), so a new target
# or drop list does not rerun a single simulation.
_study_yaml = yaml.safe_dump(config, sort_keys=False)
STUDY_CONFIG = wd.write_if_changed(
    Path("results/config") / f"study_config-{wd.text_hash(_study_yaml)}.yaml", _study_yaml)

PB_NAMES = wd.pb_factor_names(config)
PB_DESIGN = wd.pb_design(config)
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
    return wd.selected_factors(sig, config)


def bbd_design():
    return wd.bbd_design(config, bbd_names())


def bbd_results(wildcards):
    return expand("results/bbd/runs/{run}/result.json", run=list(bbd_design()["run"]))


def bbd_piles(wildcards):
    return expand("results/bbd/runs/{run}/pile.png", run=list(bbd_design()["run"]))


def pb_set_args(wildcards):
    return wd.set_args(wd.levels_of_run(config, PB_DESIGN, PB_NAMES, "pb", wildcards.run))


def pb_seed(wildcards):
    return int(wd.run_row(PB_DESIGN, wildcards.run)["seed"])


def bbd_set_args(wildcards):
    names = bbd_names()
    return wd.set_args(wd.levels_of_run(config, bbd_design(), names, "bbd", wildcards.run))


def bbd_seed(wildcards):
    return int(wd.run_row(bbd_design(), wildcards.run)["seed"])


VERIFY_SEEDS = [int(s) for s in config["verification"]["seeds"]]


def job_runtime_min(profile):
    """Time limit (minutes) of one simulation job at `profile`: config job_runtime_min, else 60."""
    return int((config.get("job_runtime_min") or {}).get(profile, 60))


def path_from_root(p):
    p = Path(p)
    return str(p if p.is_absolute() or p.exists() else ROOT / p)


# Bending verification (workflow/rules/bending.smk): switched by verification.bending.enabled.
BENDING_ON = bool(config["verification"]["bending"]["enabled"])
BENDING_SEEDS = [int(s) for s in config["verification"]["bending"]["seeds"]] if BENDING_ON else []
BENDING_PHYSICS = wd.bending_physics_hash(config, PROFILE) if BENDING_ON else None
_curve = config.get("bending_test", {}).get("measured_curve_csv") if BENDING_ON else None
MEASURED_CURVE = path_from_root(_curve) if _curve else None
BENDING_TARGETS = ["results/bending/summary.json", "results/bending/curves.png",
                   "results/bending/mats.png"] if BENDING_ON else []
