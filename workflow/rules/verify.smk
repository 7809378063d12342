# Verification: the chosen optimum with several seeds (verify_run: simulation.smk), then its summary.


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
