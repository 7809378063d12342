# Refine stage (docs/calibration.md): after verification, correct the optimum along the reduced
# model's steepest direction, one checkpoint per round, until the simulated mean angle is shown
# within target +- tolerance or the rule stops with its reason. Switched by calibration.refine.
# A killed refinement resumes from its last finished round: every round's runs and decision are
# files; a round at a setting already simulated reuses its runs.
import json

from demcal.calibrate.line import round_run_files

REFINE = CALIBRATION_DECISIONS
REFINE_ON = bool(REFINE["refine"])
# one seed list: the one-setting rule restarts it every round (max_seeds at one setting), the
# pooled-line rule walks down it (max_runs in all)
_N_SEEDS = int(REFINE["max_runs"] if REFINE["rule"] == "pooled_line" else REFINE["max_seeds"])
REFINE_SEEDS = [int(REFINE["seed_base"]) + i for i in range(1, max(_N_SEEDS, int(REFINE["max_seeds"])) + 1)]
REFINE_TARGETS = ["results/calibrated/calibration.json", "results/calibrated/rounds.png"] if REFINE_ON else []
MAX_ROUNDS = 200


wildcard_constraints:
    round=r"\d+",
    point=r"s[pm]\d+_\d+",


def decision(k):
    """Decision k of the refinement (a checkpoint: Snakemake runs it first when it is missing)."""
    return json.loads(Path(checkpoints.refine_decide.get(round=str(k)).output[0]).read_text())


def round_runs(d):
    return round_run_files(d, REFINE_SEEDS)


def inputs_before(k):
    """What decision k reads: the line, the earlier decisions and the runs they asked for."""
    earlier = [decision(j) for j in range(k)]
    return {"line": "results/refine/line.json", "factors": CAL_FACTORS,
            "decisions": [f"results/refine/decisions/{j}.json" for j in range(k)],
            "runs": [f for d in earlier for f in round_runs(d)]}


def refine_round_inputs(wildcards):
    return inputs_before(int(wildcards.round))


def refine_final_inputs(wildcards):
    """The first decision that stops the refinement, and every run of the rounds before it."""
    for k in range(MAX_ROUNDS):
        if decision(k)["action"] != "simulate":
            return {**inputs_before(k), "decision": f"results/refine/decisions/{k}.json"}
    raise WorkflowError(f"refine: no decision after {MAX_ROUNDS} rounds")


# the line: from the response surface's optimum (pb_bbd); sequential.smk's seq_summary writes it otherwise
if not SEQUENTIAL:

    rule refine_line:
        input:
            models="results/bbd/bbd_models.json",
            optimum="results/optimum/optimum.json",
            factors="results/bbd/factors.csv",
        output:
            "results/refine/line.json",
        log:
            "logs/refine/line.log",
        script:
            "../scripts/refine_line.py"

    localrules: refine_line


rule refine_levels:
    input:
        line="results/refine/line.json",
        factors=CAL_FACTORS,
    output:
        "results/refine/points/{point}/levels.json",
    log:
        "logs/refine/{point}/levels.log",
    script:
        "../scripts/refine_levels.py"


checkpoint refine_decide:
    input:
        unpack(refine_round_inputs),
    output:
        "results/refine/decisions/{round}.json",
    params:
        settings=REFINE,
        seeds=REFINE_SEEDS,
        target=config["optimisation"]["target_deg"],
        measure=MEASURE,
    log:
        "logs/refine/decision_{round}.log",
    script:
        "../scripts/refine_decide.py"


rule calibration:
    input:
        unpack(refine_final_inputs),
        # every run the calibration cost before the refine stage: the search's, or PB + BBD + verification
        design_runs=(seq_all_runs if SEQUENTIAL else lambda wc: [f"results/{st}/runs/{r}/result.json" for st, d in
                     (("pb", PB_DESIGN), ("bbd", bbd_design_now())) for r in d["run"]]),
        verify_runs=[] if SEQUENTIAL else expand("results/verify/runs/{seed}/result.json", seed=VERIFY_SEEDS),
    output:
        calibration="results/calibrated/calibration.json",
        rounds="results/calibrated/rounds.csv",
        levels="results/calibrated/levels.json",
        figure=report("results/calibrated/rounds.png", caption="../report/rounds.rst", category="5. Verification"),
    params:
        settings=REFINE,
        seeds=REFINE_SEEDS,
        target=config["optimisation"]["target_deg"],
        measure=MEASURE,
        profile=PROFILE,
    log:
        "logs/refine/calibration.log",
    script:
        "../scripts/calibration.py"
