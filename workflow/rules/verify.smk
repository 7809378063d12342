# Verification: the chosen optimum (factors outside the BBD at baseline) with several seeds.


rule verify_run:
    input:
        yade=YADE_SOURCES,
        sets="results/optimum/set_args.txt",
    output:
        result="results/verify/runs/{seed}/result.json",
        pile="results/verify/runs/{seed}/pile.png",
    params:
        physics=PHYSICS,
        profile=PROFILE,
    log:
        "logs/verify/run_{seed}.log",
    benchmark:
        "results/benchmarks/verify/run_{seed}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=job_runtime_min(PROFILE),
    shell:
        "OMP_NUM_THREADS=1 {DEMCAL} repose --config {STUDY_CONFIG} --profile {params.profile} "
        "--seed {wildcards.seed} $(cat {input.sets}) --out results/verify/runs/{wildcards.seed} > {log} 2>&1"


rule verify_summary:
    input:
        optimum="results/optimum/optimum.json",
        results=expand("results/verify/runs/{seed}/result.json", seed=VERIFY_SEEDS),
    output:
        summary="results/verify/summary.json",
        detail="results/verify/runs_detail.csv",
        runs="results/verify/runs.csv",
        figure=report("results/verify/verification.png", caption="../report/verification.rst", category="5. Verification"),
    params:
        seeds=VERIFY_SEEDS,
        measure=MEASURE,
        target=config["optimisation"]["target_deg"],
    log:
        "logs/verify/summary.log",
    script:
        "../scripts/verify_summary.py"
