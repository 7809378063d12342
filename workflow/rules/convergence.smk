# Convergence study: one knob of a base profile refined at a time, the same seeds for every
# variant, then the table that says which knob (and which profile) is converged.
# Target: `snakemake -j2 convergence` (not part of `all`).
from demcal import convergence as conv

CONV = config["convergence"]
CONV_SEEDS = [int(s) for s in CONV["seeds"]]
for _p in CONV["profiles"]:
    if _p not in config["profiles"]:
        raise WorkflowError(f"config error: convergence.profiles: {_p!r} is not in profiles "
                            f"({sorted(config['profiles'])})")
try:
    CONV_VARIANTS = {p: conv.variants(config["profiles"][p], CONV["refine_by"]) for p in CONV["profiles"]}
except UserError as exc:
    raise WorkflowError(f"config error: {exc}")
CONV_RUNS = [f"results/convergence/{p}/{v}/{s}/result.json"
             for p, vs in CONV_VARIANTS.items() for v in vs for s in CONV_SEEDS]


wildcard_constraints:
    cprofile=r"[A-Za-z0-9_.-]+",
    variant=r"[A-Za-z0-9_]+",


def conv_profile_set(wildcards):
    knobs = CONV_VARIANTS[wildcards.cprofile][wildcards.variant]
    return " ".join(f"--profile-set {k}={v!r}" for k, v in knobs.items())


rule convergence:
    input:
        "results/convergence/table.md",


rule conv_run:
    input:
        yade=YADE_SOURCES,
    output:
        result="results/convergence/{cprofile}/{variant}/{seed}/result.json",
        pile="results/convergence/{cprofile}/{variant}/{seed}/pile.png",
    params:
        physics=lambda wc: wd.physics_hash(config, wc.cprofile),
        profile_set=conv_profile_set,
    log:
        "logs/convergence/{cprofile}/{variant}/{seed}.log",
    benchmark:
        "results/benchmarks/convergence/{cprofile}/{variant}/{seed}.tsv"
    threads: 1
    resources:
        mem_mb=4000,
        # the profile's limit times the variant's cost: a lab-speed rung runs ~30x a factor-30 base
        runtime=lambda wc: max(1, round(job_runtime_min(wc.cprofile) * conv.cost_multiplier(
            config["profiles"][wc.cprofile], CONV_VARIANTS[wc.cprofile][wc.variant]))),
    shell:
        "OMP_NUM_THREADS=1 {DEMCAL} repose --config {STUDY_CONFIG} --profile {wildcards.cprofile} "
        "{params.profile_set} --seed {wildcards.seed} "
        "--out results/convergence/{wildcards.cprofile}/{wildcards.variant}/{wildcards.seed} > {log} 2>&1"


rule conv_table:
    input:
        results=CONV_RUNS,
    output:
        runs="results/convergence/runs.csv",
        table="results/convergence/table.csv",
        ladders="results/convergence/ladders.csv",
        markdown="results/convergence/table.md",
        summary="results/convergence/summary.json",
        figure="results/convergence/convergence.png",
    params:
        variants=CONV_VARIANTS,
        base_settings={p: config["profiles"][p] for p in CONV["profiles"]},
        tolerance=CONV["tolerance_deg"],
        measure=MEASURE,
    log:
        "logs/convergence/table.log",
    script:
        "../scripts/convergence_table.py"
