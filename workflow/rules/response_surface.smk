# Box-Behnken design on the chosen factors (others at baseline), its runs, the full and reduced
# quadratic models, ANOVA, diagnostics and response surfaces.

# from_screening: true makes the BBD wait for the screening checkpoint (its factors are the
# significant ones); otherwise the BBD factors are in the config and the BBD runs need no PB run.
SCREEN_INPUT = "results/pb/pb_significance.csv" if config["response_surface"]["from_screening"] else []


rule bbd_setup:
    input:
        screen=SCREEN_INPUT,
    output:
        factors="results/bbd/factors.csv",
        design="results/bbd/design.csv",
    params:
        stage="bbd",
        names=lambda wc: bbd_names(),
        tables=lambda wc: wd.stage_digest(config, "bbd", bbd_names()),  # rerun when they change
    log:
        "logs/bbd/setup.log",
    script:
        "../scripts/stage_setup.py"


rule bbd_run:
    input:
        yade=YADE_SOURCES,
        screen=SCREEN_INPUT,
    output:
        result="results/bbd/runs/{run}/result.json",
        pile="results/bbd/runs/{run}/pile.png",
    params:
        seed=bbd_seed,
        sets=bbd_set_args,
        physics=PHYSICS,
        profile=PROFILE,
    log:
        "logs/bbd/run_{run}.log",
    benchmark:
        "results/benchmarks/bbd/run_{run}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=job_runtime_min(PROFILE),
    shell:
        "OMP_NUM_THREADS=1 {DEMCAL} repose --config {STUDY_CONFIG} --profile {params.profile} "
        "--seed {params.seed} {params.sets} --out results/bbd/runs/{wildcards.run} > {log} 2>&1"


rule bbd_collect:
    input:
        factors="results/bbd/factors.csv",
        design="results/bbd/design.csv",
        results=bbd_results,
    output:
        runs="results/bbd/runs.csv",
        detail="results/bbd/runs_detail.csv",
        table5=report("results/bbd/table5_bbd_runs.csv", caption="../report/table5.rst", category="3. Response surface (BBD)"),
        table5_md="results/bbd/table5_bbd_runs.md",
    params:
        measure=MEASURE,
        response=RESPONSE,
        stage="bbd",
    log:
        "logs/bbd/collect.log",
    script:
        "../scripts/collect_runs.py"


rule bbd_analysis:
    input:
        runs="results/bbd/runs.csv",
        factors="results/bbd/factors.csv",
    output:
        anova_full="results/bbd/bbd_anova_full.csv",
        anova_reduced="results/bbd/bbd_anova_reduced.csv",
        models="results/bbd/bbd_models.json",
        diagnostics="results/bbd/bbd_diagnostics.csv",
        table6=report("results/bbd/table6_anova_full.csv", caption="../report/table6.rst", category="3. Response surface (BBD)"),
        table6_md="results/bbd/table6_anova_full.md",
        table7=report("results/bbd/table7_anova_reduced.csv", caption="../report/table7.rst", category="3. Response surface (BBD)"),
        table7_md="results/bbd/table7_anova_reduced.md",
        pred=report("results/bbd/bbd_reduced_predicted_vs_actual.png", caption="../report/diagnostics.rst", category="3. Response surface (BBD)"),
        normal=report("results/bbd/bbd_reduced_normal_residuals.png", caption="../report/diagnostics.rst", category="3. Response surface (BBD)"),
        resid=report("results/bbd/bbd_reduced_residuals_vs_predicted.png", caption="../report/diagnostics.rst", category="3. Response surface (BBD)"),
        surfaces=report(directory("results/bbd/surfaces"), patterns=["{name}.png"], caption="../report/surfaces.rst", category="3. Response surface (BBD)"),
        solutions="results/optimum/optimum_solutions.csv",
        note="results/optimum/optimum_note.txt",
    params:
        response=RESPONSE,
        drop=config["response_surface"].get("drop") if config["response_surface"]["reduction"] == "drop" else None,
        alpha=config["response_surface"]["alpha_out"],
        target=config["optimisation"]["target_deg"],
        half_width=config["optimisation"].get("target_half_width"),
        starts=config["optimisation"]["starts"],
        seed=config["optimisation"]["seed"],
    log:
        "logs/bbd/analysis.log",
    script:
        "../scripts/bbd_analysis.py"
