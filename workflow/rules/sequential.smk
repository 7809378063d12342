# Sequential calibration (calibration.method: sequential; docs/calibration.md, "Sequential
# calibration"): in place of PB -> BBD -> optimum, rounds of `batch` runs chosen by a Gaussian-process
# emulator, one checkpoint per round, until the emulator's best setting is likely on target (or the
# search's budget is spent); that setting and the emulator's steepest direction there become the
# refine stage's line, and the refine stage's verification decides `calibrated`.
# A killed search resumes from its last finished round: each decision and each run is a file, and a
# decision is a pure function of the runs before it (round k uses seed + k).
import json

from demcal.calibrate.sequential_files import round_run_files as seq_round_run_files
from demcal.design.factors import factor_table, sequential_factors

SEQ = config["calibration"]["sequential"]
SEQ_NAMES = sequential_factors(config) if SEQUENTIAL else []
SEQ_MAX_ROUNDS = int(SEQ["max_runs"]) // int(SEQ["batch"]) + 2  # the start, one round per batch, the hand-over
# calibration.fidelities: the cheap profile's runs go to results/sequential/cheap/ (seq_cheap_run)
SEQ_CHEAP = (config["calibration"].get("fidelities") or {}).get("cheap") if SEQUENTIAL else None
# calibration.posterior.bending: the mat's strength as a second response of the posterior; then the
# angle's own posterior goes to results/sequential/posterior_angle/ and the joint one to calibrated/
SEQ_BENDING = config["calibration"]["posterior"]["bending"] if SEQUENTIAL else {}
SEQ_BENDING_ON = bool(SEQ_BENDING.get("enabled"))
SEQ_BENDING_POINTS = list(range(int(SEQ_BENDING["settings"]))) if SEQ_BENDING_ON else []
SEQ_POSTERIOR_ANGLE = "results/sequential/posterior_angle" if SEQ_BENDING_ON else "results/calibrated"


wildcard_constraints:
    level="runs|cheap",
    bpoint=r"\d+",  # a setting of the posterior's bending runs


def seq_decision(k):
    """Decision k of the search (a checkpoint: Snakemake runs it first when it is missing)."""
    return json.loads(Path(checkpoints.seq_decide.get(round=str(k)).output[0]).read_text())


def seq_inputs_before(k):
    earlier = [seq_decision(j) for j in range(k)]
    return {"factors": "results/sequential/factors.csv",
            "decisions": [f"results/sequential/decisions/{j}.json" for j in range(k)],
            "runs": [f for d in earlier for f in seq_round_run_files(d)],
            "cheap_runs": [f for d in earlier for f in seq_round_run_files(d, "cheap")]}


def seq_final_inputs(wildcards=None):
    """The decision that hands over, and every run and decision before it."""
    for k in range(SEQ_MAX_ROUNDS):
        if seq_decision(k)["action"] != "simulate":
            return {**seq_inputs_before(k), "final": f"results/sequential/decisions/{k}.json"}
    raise WorkflowError(f"sequential: no hand-over after {SEQ_MAX_ROUNDS} rounds")


def seq_all_runs(wildcards=None):
    """Every run of the search, at both fidelities (what calibration.json counts)."""
    i = seq_final_inputs()
    return i["runs"] + i["cheap_runs"]


rule seq_factors:
    output:
        "results/sequential/factors.csv",
    params:
        # the ranges searched: response_surface.ranges where given, else the factor's own range;
        # the table's text is the rerun trigger (a new range restarts the search)
        table=factor_table(config, SEQ_NAMES, "bbd").to_csv(index=False) if SEQUENTIAL else "",
    log:
        "logs/sequential/factors.log",
    run:
        Path(output[0]).write_text(params.table)


checkpoint seq_decide:
    input:
        unpack(lambda wc: seq_inputs_before(int(wc.round))),
    output:
        "results/sequential/decisions/{round}.json",
    params:
        calibration=CALIBRATION_DECISIONS,
        target=config["optimisation"]["target_deg"],
        tolerance=config["calibration"]["tolerance_deg"],
        measure=MEASURE,
    log:
        "logs/sequential/decision_{round}.log",
    script:
        "../scripts/sequential_decide.py"


rule seq_levels:
    input:
        decision="results/sequential/decisions/{round}.json",
        factors="results/sequential/factors.csv",
    output:
        "results/sequential/{level}/{round}/{seed}/levels.json",
    log:
        "logs/sequential/{level}/{round}/levels_{seed}.log",
    script:
        "../scripts/sequential_levels.py"


# the refine stage's line comes from here only in sequential mode (refine.smk's refine_line otherwise)
if SEQUENTIAL:

    rule seq_summary:
        input:
            unpack(seq_final_inputs),
        output:
            line="results/refine/line.json",
            summary="results/sequential/summary.json",
            table=report("results/sequential/runs.csv", caption="../report/sequential_runs.rst", category="4. Sequential search"),
            figure=report("results/sequential/search.png", caption="../report/sequential_search.rst", category="4. Sequential search"),
        params:
            measure=MEASURE,
            target=config["optimisation"]["target_deg"],
            tolerance=config["calibration"]["tolerance_deg"],
            threshold=SEQ["threshold"],
        log:
            "logs/sequential/summary.log",
        script:
            "../scripts/sequential_summary.py"

    localrules: seq_summary


rule seq_posterior:
    input:
        unpack(seq_final_inputs),
    output:
        csv=f"{SEQ_POSTERIOR_ANGLE}/posterior.csv",
        json=f"{SEQ_POSTERIOR_ANGLE}/posterior.json",
        figure=report(f"{SEQ_POSTERIOR_ANGLE}/posterior.png", caption="../report/posterior.rst", category="5. Verification"),
    params:
        calibration=CALIBRATION_DECISIONS,  # the angle's posterior reads the search's settings only
        measure=MEASURE,
        target=config["optimisation"]["target_deg"],
        tolerance=config["calibration"]["tolerance_deg"],
    log:
        "logs/sequential/posterior.log",
    script:
        "../scripts/sequential_posterior.py"


# ---- the bending strength as a second response (calibration.posterior.bending) -----------------
if SEQ_BENDING_ON:

    # a checkpoint, so that each mat run is judged by its own levels' content (an ancient input
    # plus the content as a param, the pb_run pattern): a rerun of the angle's posterior that
    # writes the same settings (it is deterministic) reruns no mat
    checkpoint seq_bending_design:
        input:
            sample=f"{SEQ_POSTERIOR_ANGLE}/posterior.csv",
            factors="results/sequential/factors.csv",
        output:
            levels=expand("results/posterior_bending/{point}/levels.json", point=SEQ_BENDING_POINTS),
        params:
            # where the mats go, not measured_sd_Pa: a new measurement uncertainty reruns no mat
            settings={k: SEQ_BENDING[k] for k in ("settings", "seeds", "seed_base")},
        log:
            "logs/posterior_bending/design.log",
        script:
            "../scripts/sequential_bending_design.py"

    def seq_bending_levels(bpoint):
        """The levels file of one mat setting, through the design checkpoint."""
        return checkpoints.seq_bending_design.get().output.levels[int(bpoint)]

    def seq_bending_runs(wildcards=None):
        from demcal.calibrate.posterior_inputs import bending_seeds
        seeds = bending_seeds(SEQ_BENDING, len(SEQ_BENDING_POINTS))
        return [f"results/posterior_bending/{i}/runs/{s}/result.json" for i in SEQ_BENDING_POINTS for s in seeds[i]]

    rule seq_posterior_joint:
        input:
            unpack(seq_final_inputs),
            bending_levels=expand("results/posterior_bending/{point}/levels.json", point=SEQ_BENDING_POINTS),
            bending_runs=seq_bending_runs,
        output:
            csv="results/calibrated/posterior.csv",
            json="results/calibrated/posterior.json",
            figure=report("results/calibrated/posterior.png", caption="../report/posterior_joint.rst", category="5. Verification"),
        params:
            calibration=config["calibration"],
            measure=MEASURE,
            target=config["optimisation"]["target_deg"],
            tolerance=config["calibration"]["tolerance_deg"],
            measured_strength=config.get("bending_test", {}).get("measured_strength_Pa"),
        log:
            "logs/sequential/posterior_joint.log",
        script:
            "../scripts/sequential_posterior_joint.py"

    localrules: seq_bending_design, seq_posterior_joint
