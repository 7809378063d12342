# Every YADE simulation of the workflow: one rule template (pb_run) and the rules made from it.
# A run is `demcal repose` or `demcal bending` on the study config at a profile; what selects the
# run (a design row, the optimum's levels file, a profile variant) is its `select` parameter.
# Rerun triggers: the physics hash (params), the test's YADE sources (inputs), and for a design run its
# own row of design.csv (params.row: a new range or centre point reruns only the rows it changes).
# The set-up rules are checkpoints and a run asks for its design through them, so a run is judged
# (row, physics) only after its design is current: otherwise Snakemake defers the parameter check
# of a job whose upstream reruns, and a changed row would not rerun in that call.
# `use rule ... with:` replaces input, output, log and benchmark, and overrides params by name.


rule pb_run:
    input:
        code=YADE_CODE["repose"],
        design=lambda wc: ancient(checkpoints.pb_setup.get().output.design),
    output:
        result="results/pb/runs/{run}/result.json",
        image="results/pb/runs/{run}/pile.png",
    params:
        test="repose",
        physics=PHYSICS,
        profile=PROFILE,
        row=lambda wc: design_row("pb", wc.run),
        select=lambda wc, input: f"--design {input.design} --run {wc.run}",
        out=lambda wc, output: str(Path(output.result).parent),
    log:
        "logs/pb/run_{run}.log",
    benchmark:
        "results/benchmarks/pb/run_{run}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=job_runtime_min(PROFILE),
    shell:
        "OMP_NUM_THREADS=1 {DEMCAL} {params.test} --config {STUDY_CONFIG} --profile {params.profile} "
        "{params.select} --out {params.out} > {log} 2>&1"


use rule pb_run as bbd_run with:
    input:
        code=YADE_CODE["repose"],
        design=lambda wc: ancient(checkpoints.bbd_setup.get().output.design),
        screen=SCREEN_INPUT,
    output:
        result="results/bbd/runs/{run}/result.json",
        image="results/bbd/runs/{run}/pile.png",
    params:
        row=lambda wc: design_row("bbd", wc.run),
    log:
        "logs/bbd/run_{run}.log",
    benchmark:
        "results/benchmarks/bbd/run_{run}.tsv"


# verification: the chosen optimum (factors outside the BBD at baseline), one run per seed
use rule pb_run as verify_run with:
    input:
        code=YADE_CODE["repose"],
        levels="results/optimum/optimum.json",
    output:
        result="results/verify/runs/{seed}/result.json",
        image="results/verify/runs/{seed}/pile.png",
    params:
        row=None,
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/verify/run_{seed}.log",
    benchmark:
        "results/benchmarks/verify/run_{seed}.tsv"


# the mat test at the final setting (BENDING_LEVELS: the refine stage's, else the optimum's);
# off when verification.bending.enabled is false
use rule pb_run as bending_run with:
    input:
        code=YADE_CODE["bending"],
        levels=BENDING_LEVELS,
    output:
        result="results/bending/runs/{seed}/result.json",
        curve="results/bending/runs/{seed}/bending.csv",
        image="results/bending/runs/{seed}/mat.png",
    params:
        test="bending",
        physics=BENDING_PHYSICS,
        row=None,
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/bending/run_{seed}.log",
    benchmark:
        "results/benchmarks/bending/run_{seed}.tsv"


# the posterior's second response: the mat test at settings spread over the angle's posterior
# (sequential.smk, calibration.posterior.bending), one run per seed listed in the levels file
use rule pb_run as seq_bending_run with:
    input:
        code=YADE_CODE["bending"],
        levels=lambda wc: ancient(seq_bending_levels(wc.bpoint)),
    output:
        result="results/posterior_bending/{bpoint}/runs/{seed}/result.json",
        curve="results/posterior_bending/{bpoint}/runs/{seed}/bending.csv",
        image="results/posterior_bending/{bpoint}/runs/{seed}/mat.png",
    params:
        test="bending",
        physics=bending_physics_hash(config, PROFILE) if SEQ_BENDING_ON else None,
        row=lambda wc: Path(seq_bending_levels(wc.bpoint)).read_text(),  # its setting and seeds: the rerun trigger
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/posterior_bending/{bpoint}/run_{seed}.log",
    benchmark:
        "results/benchmarks/posterior_bending/{bpoint}/run_{seed}.tsv"


# convergence study: a variant of a base profile (one knob refined), the same seeds for every variant
use rule pb_run as conv_run with:
    input:
        code=YADE_CODE["repose"],
    output:
        result="results/convergence/{cprofile}/{variant}/{seed}/result.json",
        image="results/convergence/{cprofile}/{variant}/{seed}/pile.png",
    params:
        physics=lambda wc: physics_hash(config, wc.cprofile),
        profile=lambda wc: wc.cprofile,
        row=None,
        select=lambda wc: f"{conv_profile_set(wc)} --seed {wc.seed}",
    log:
        "logs/convergence/{cprofile}/{variant}/{seed}.log",
    benchmark:
        "results/benchmarks/convergence/{cprofile}/{variant}/{seed}.tsv"
    resources:
        mem_mb=4000,
        # the profile's limit times the variant's cost: a lab-speed rung runs ~30x a factor-30 base
        runtime=lambda wc: max(1, round(job_runtime_min(wc.cprofile) * conv.cost_multiplier(
            config["profiles"][wc.cprofile], CONV_VARIANTS[wc.cprofile][wc.variant]))),


# refinement: a point on the refinement line (refine.smk), one run per seed of the refine seed list
use rule pb_run as refine_run with:
    input:
        code=YADE_CODE["repose"],
        levels="results/refine/points/{point}/levels.json",
    output:
        result="results/refine/points/{point}/runs/{seed}/result.json",
        image="results/refine/points/{point}/runs/{seed}/pile.png",
    params:
        row=None,
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/refine/{point}/run_{seed}.log",
    benchmark:
        "results/benchmarks/refine/{point}/run_{seed}.tsv"


# sequential search: one run of a round (sequential.smk), its seed fresh and in its path
use rule pb_run as seq_run with:
    input:
        code=YADE_CODE["repose"],
        levels="results/sequential/runs/{round}/{seed}/levels.json",
    output:
        result="results/sequential/runs/{round}/{seed}/result.json",
        image="results/sequential/runs/{round}/{seed}/pile.png",
    params:
        row=None,
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/sequential/{round}/run_{seed}.log",
    benchmark:
        "results/benchmarks/sequential/{round}/run_{seed}.tsv"


# sequential search, cheap fidelity (calibration.fidelities.cheap): the same run at the cheap profile
use rule pb_run as seq_cheap_run with:
    input:
        code=YADE_CODE["repose"],
        levels="results/sequential/cheap/{round}/{seed}/levels.json",
    output:
        result="results/sequential/cheap/{round}/{seed}/result.json",
        image="results/sequential/cheap/{round}/{seed}/pile.png",
    params:
        physics=physics_hash(config, SEQ_CHEAP) if SEQ_CHEAP else None,
        profile=SEQ_CHEAP,
        row=None,
        select=lambda wc, input: f"--levels {input.levels} --seed {wc.seed}",
    log:
        "logs/sequential/cheap/{round}/run_{seed}.log",
    benchmark:
        "results/benchmarks/sequential/cheap/{round}/run_{seed}.tsv"
    resources:
        mem_mb=2000,
        runtime=job_runtime_min(SEQ_CHEAP) if SEQ_CHEAP else 60,
