"""Malformed study configs stop `snakemake -n` before any job, with a message naming the field.

Fast: a dry run never starts YADE. Each case mutates the default config/config.yaml.
"""
from __future__ import annotations

import copy
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from demcal.paths import ROOT  # noqa: E402
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
BASE = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


def dry_run(tmp_path, cfg, *extra):
    cfgfile = tmp_path / "study.yaml"
    cfgfile.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return subprocess.run([str(SNAKEMAKE), "-n", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                           "--configfile", str(cfgfile), *extra],
                          capture_output=True, text=True, timeout=300)


def _set(path, value):
    def f(c):
        *head, last = path.split(".")
        for k in head:
            c = c[k]
        c[last] = value
    return f


def _del(path):
    def f(c):
        *head, last = path.split(".")
        for k in head:
            c = c[k]
        del c[last]
    return f


def _chain(*fs):
    def f(c):
        for g in fs:
            g(c)
    return f


CASES = {
    # id: (mutation, text the message must contain)
    "wrong_type_density": (_set("materials.RRS.density", "heavy"), "density"),
    "unknown_key_material": (_set("materials.RRS.densty", 1130.0), "densty"),
    "unknown_section": (_set("screnning", {"runs": 12}), "screnning"),
    "low_ge_high": (_chain(_set("factors.X4.low", 0.3), _set("factors.X4.high", 0.1)), "factors.X4"),
    "negative_density": (_set("materials.RHB.density", -500.0), "density"),
    "missing_material": (_del("materials.RHB"), "RHB"),
    "empty_screen_design": (_set("screening.factors", []), "factors"),
    "unknown_factor_in_screen": (_set("screening.factors", ["X4", "X99"]), "X99"),
    "bbd_two_factors": (_set("response_surface.factors", ["X4", "X6"]), "response_surface"),
    "bbd_range_low_ge_high": (_set("response_surface.ranges.X9", {"low": 1.5, "high": 0.5}),
                              "response_surface.ranges.X9"),
    "drop_term_outside_bbd": (_set("response_surface.drop", ["X5", "X4^2"]), "response_surface.drop"),
    "pb_runs_not_a_pb_size": (_set("screening.runs", 10), "runs"),
    "pb_too_small": (_set("screening.runs", 8), "screening.runs"),
    "restitution_above_one": (_set("contact.pairs.RRS-RRS.restitution", 1.5), "restitution"),
    "missing_target": (_del("optimisation.target_deg"), "target_deg"),
    "undefined_profile": (_set("profile", "huge"), "profile"),
    "negative_seed": (_set("verification.seeds", [-1, 2]), "seeds"),
    "factor_on_unknown_pair": (_set("factors.X1.pair", "RHB-glass"), "factors.X1.pair"),
    "bending_negative_measured_peak": (_set("bending_test.measured_strength_Pa", -51009.0),
                                       "['bending_test']['measured_strength_Pa']"),
    "bending_empty_seed_list": (_set("verification.bending.seeds", []), "['verification']['bending']['seeds']"),
    "bending_without_mat_profile": (_set("bending_profiles", {"paper": BASE["bending_profiles"]["paper"]}),
                                    "verification.bending.enabled"),
    # every profile key is declared: a dead or misspelt knob stops the study instead of running on defaults
    "profile_unknown_knob": (_set("profiles.standard.rest_kinetic_ratio", 1.0e-3), "rest_kinetic_ratio"),
    "mat_profile_unknown_knob": (_set("bending_profiles.standard.hold_tme", 0.2), "hold_tme"),
    "bending_test_unknown_key": (_set("bending_test.spam", 0.08), "spam"),
    "bonds_unknown_key": (_set("bending_test.bonds.bond_factr", 1.0), "bond_factr"),
    "drop_term_of_no_factor": (_set("response_surface.drop", ["X4", "X4:X7"]), "response_surface.drop"),
    "factor_id_reads_as_interaction": (_set("factors.X1X2", dict(BASE["factors"]["X1"])), "X1X2"),
    "runtime_of_unknown_profile": (_set("job_runtime_min", {"tiny": 10, "huge": 60}), "job_runtime_min.huge"),
    "runtime_zero_minutes": (_set("job_runtime_min", {"tiny": 0}), "job_runtime_min"),
    # calibration.method: sequential
    "unknown_method": (_set("calibration.method", "bayes"), "'bayes' is not one of"),
    "sequential_from_screening": (_chain(_set("calibration.method", "sequential"),
                                         _set("response_surface.from_screening", True)),
                                  "response_surface.from_screening"),
    "fidelities_with_pb_bbd": (_set("calibration.fidelities", {"cheap": "tiny"}), "calibration.fidelities"),
    "fidelities_unknown_profile": (_chain(_set("calibration.method", "sequential"),
                                          _set("calibration.fidelities", {"cheap": "tinier"})),
                                   "calibration.fidelities.cheap"),
    "fidelities_expensive_not_the_profile": (_chain(_set("calibration.method", "sequential"),
                                                    _set("calibration.fidelities", {"cheap": "tiny", "expensive": "quick"})),
                                             "calibration.fidelities.expensive"),
    "sequential_without_refine": (_chain(_set("calibration.method", "sequential"), _set("calibration.refine", False)),
                                  "calibration.refine"),
    "sequential_unknown_factor": (_chain(_set("calibration.method", "sequential"),
                                         _set("calibration.sequential", {"factors": ["X9", "X42"]})),
                                  "calibration.sequential.factors"),
    "sequential_budget_below_start": (_chain(_set("calibration.method", "sequential"),
                                             _set("calibration.sequential", {"max_runs": 10})),
                                      "calibration.sequential.max_runs"),
    "sequential_unknown_key": (_chain(_set("calibration.method", "sequential"),
                                      _set("calibration.sequential", {"bach": 2})), "bach"),
    # calibration.posterior.bending: the second response
    "posterior_bending_with_pb_bbd": (_set("calibration.posterior", {"bending": {"enabled": True, "measured_sd_Pa": 2500}}),
                                      "calibration.posterior.bending.enabled"),
    "posterior_bending_without_sd": (_chain(_set("calibration.method", "sequential"),
                                            _set("calibration.posterior", {"bending": {"enabled": True}})),
                                     "calibration.posterior.bending.measured_sd_Pa"),
    "posterior_bending_one_seed": (_chain(_set("calibration.method", "sequential"),
                                          _set("calibration.posterior", {"bending": {"enabled": True, "seeds": 1,
                                                                                     "measured_sd_Pa": 2500}})),
                                   "['bending']['seeds']"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_malformed_config_fails_before_any_job(tmp_path, case):
    mutate, field = CASES[case]
    cfg = copy.deepcopy(BASE)
    mutate(cfg)
    res = dry_run(tmp_path, cfg)
    out = res.stdout + res.stderr
    assert res.returncode != 0, out
    assert field in out, out
    assert "Job stats" not in out and "rule pb_run" not in out, out  # nothing was scheduled
    assert not (tmp_path / "results").exists() or not any((tmp_path / "results").rglob("*.json"))


@pytest.mark.parametrize("cfgfile", ["config/config.yaml", "config/tiny.yaml",
                                     "config/examples/dry_sand.yaml"])
def test_shipped_configs_dry_run(tmp_path, cfgfile):
    if not (ROOT / cfgfile).exists():
        pytest.skip(f"{cfgfile} not present")
    res = subprocess.run([str(SNAKEMAKE), "-n", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                          "--configfile", str(ROOT / cfgfile)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    method = yaml.safe_load((ROOT / cfgfile).read_text()).get("calibration", {}).get("method", "pb_bbd")
    assert ("seq_decide" if method == "sequential" else "pb_run") in res.stdout


def test_extends_chain_and_screening_checkpoint(tmp_path):
    """A study that extends tiny.yaml (which extends config.yaml) and takes its BBD factors from the
    screening checkpoint: the DAG builds, with tiny's PB-8 and two verification seeds."""
    cfgfile = tmp_path / "fs.yaml"
    cfgfile.write_text("extends: config/tiny.yaml\nresponse_surface:\n  from_screening: true\n  factors: null\n")
    res = subprocess.run([str(SNAKEMAKE), "-n", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                          "--configfile", str(cfgfile)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    stats = res.stdout.split("Job stats:")[1].split("\n\n")[0]  # the table only
    assert re.search(r"pb_run\s+8\b", stats) and re.search(r"verify_run\s+2\b", stats), stats
    assert "bbd_run" not in stats  # unknown until the screening checkpoint has run


@pytest.mark.parametrize("cfgfile, n_bending", [("config/tiny.yaml", 2), ("config/examples/dry_sand.yaml", 0)])
def test_bending_jobs_follow_the_switch(tmp_path, cfgfile, n_bending):
    """tiny bends two mats at the optimum; the dry sand forms no mat, so its DAG has no bending job."""
    res = subprocess.run([str(SNAKEMAKE), "-n", "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                          "--configfile", str(ROOT / cfgfile)], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    stats = res.stdout.split("Job stats:")[1].split("\n\n")[0]
    if n_bending:
        assert re.search(rf"bending_run\s+{n_bending}\b", stats) and re.search(r"bending_summary\s+1\b", stats), stats
    else:
        assert "bending" not in stats, stats


def dry_run_convergence(tmp_path, cfgfile):
    """`snakemake -n convergence` of a shipped overlay: the result and its job-stats block."""
    res = subprocess.run([str(SNAKEMAKE), "-n", "convergence", "-s", str(ROOT / "Snakefile"),
                          "--directory", str(tmp_path), "--configfile", str(ROOT / cfgfile)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return res, res.stdout.split("Job stats:")[1].split("\n\n")[0]


def test_near_real_convergence_overlay_dry_run(tmp_path):
    """The committed overlay behind the near-real lift ladder (docs/measurements) builds its DAG: 4 lift levels
    (factors 30, 10, 3, 1 = the lab speed) x 3 seeds, and nothing of the study."""
    res, stats = dry_run_convergence(tmp_path, "config/research/convergence_near_real.yaml")
    assert re.search(r"conv_run\s+12\b", stats), stats
    assert "pb_run" not in stats, stats
    # the lab-speed rung (30x slower lift) gets 30x the candidate's time limit, the base its own
    limits = {m.group(1): int(m.group(2)) for m in re.finditer(
        r"output: results/convergence/candidate/(\w+)/101/result.json.*?runtime=(\d+)", res.stdout, re.S)}
    assert limits == {"base": 10, "lift_speed_factor": 30, "lift_speed_factor_2": 100,
                      "lift_speed_factor_3": 300}, limits


def test_two_seed_lab_speed_overlay_dry_run(tmp_path):
    """The 2-seed lab-speed table (docs/measurements) comes from this chained overlay: the same 4 lift levels on
    seeds 101 and 103 only."""
    res, stats = dry_run_convergence(tmp_path, "config/research/convergence_near_real_2seeds.yaml")
    assert re.search(r"conv_run\s+8\b", stats), stats
    assert "/104/" not in res.stdout


def test_sequential_method_is_one_key_and_replaces_the_paper_path(tmp_path):
    """calibration.method: sequential on the default study: the search's first decision and the
    refine stage are scheduled, no PB/BBD run; its factors are response_surface.factors."""
    cfg = copy.deepcopy(BASE)
    cfg["calibration"]["method"] = "sequential"
    res = dry_run(tmp_path, cfg)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    assert "seq_decide" in out and "seq_factors" in out, out
    for rule in ("pb_run", "bbd_run", "optimum", "verify_run", "study_summary"):
        assert f"rule {rule}:" not in out, out


def test_bending_as_a_second_response_schedules_its_runs_and_the_joint_posterior(tmp_path):
    """calibration.posterior.bending on a sequential study: 4 settings x 2 seeds of the mat test
    are planned after the angle's posterior, which moves to results/sequential/posterior_angle/."""
    cfg = copy.deepcopy(BASE)
    cfg["calibration"]["method"] = "sequential"
    cfg["calibration"]["posterior"] = {"bending": {"enabled": True, "settings": 4, "measured_sd_Pa": 2550.0}}
    res = dry_run(tmp_path, cfg)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    stats = out.split("Job stats:")[1].split("\n\n")[0]
    for rule, n in (("seq_posterior", 1), ("seq_bending_design", 1), ("seq_bending_run", 8), ("seq_posterior_joint", 1)):
        assert re.search(rf"{rule}\s+{n}\b", stats), stats
    assert "results/sequential/posterior_angle/posterior.csv" in out


def test_sequential_searches_its_own_factor_list_without_a_response_surface_list(tmp_path):
    """calibration.sequential.factors alone (no response_surface.factors) is a complete sequential study."""
    cfg = copy.deepcopy(BASE)
    cfg["calibration"]["method"] = "sequential"
    cfg["calibration"]["sequential"] = {"factors": ["X9", "X10"]}
    del cfg["response_surface"]["factors"]
    res = dry_run(tmp_path, cfg)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "seq_decide" in res.stdout


def test_posterior_settings_do_not_rerun_the_search(tmp_path):
    """The search's first decision is made (no YADE: the start design), then the second response is
    switched on and its measurement uncertainty changed: Snakemake must find the decision up to
    date (CALIBRATION_DECISIONS keeps calibration.posterior out of the decisions' params)."""
    cfg = copy.deepcopy(BASE)
    cfg["calibration"]["method"] = "sequential"
    cfgfile = tmp_path / "study.yaml"
    target = "results/sequential/decisions/0.json"

    def smk(*args):
        cfgfile.write_text(yaml.safe_dump(cfg, sort_keys=False))
        return subprocess.run([str(SNAKEMAKE), "-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
                               "--configfile", str(cfgfile), "-j1", *args, "--", target],
                              capture_output=True, text=True, timeout=300)

    made = smk()
    assert made.returncode == 0 and (tmp_path / target).is_file(), made.stdout + made.stderr
    for sd in (2550.0, 5000.0):
        cfg["calibration"]["posterior"] = {"bending": {"enabled": True, "measured_sd_Pa": sd}}
        res = smk("-n")
        assert res.returncode == 0, res.stdout + res.stderr
        assert "Nothing to be done" in res.stdout + res.stderr, res.stdout + res.stderr
    # the control: a setting the decisions do read reruns it
    cfg["calibration"]["sequential"] = {"threshold": 0.8}
    res = smk("-n")
    assert "seq_decide" in res.stdout, res.stdout + res.stderr
