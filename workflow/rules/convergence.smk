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
