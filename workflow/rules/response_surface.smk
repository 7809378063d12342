# Box-Behnken design on the chosen factors (others at baseline), its runs (bbd_run: simulation.smk), the full and reduced
# quadratic models, ANOVA, diagnostics and response surfaces.

# from_screening: true makes the BBD wait for the screening checkpoint (its factors are the
# significant ones); otherwise the BBD factors are in the config and the BBD runs need no PB run.
SCREEN_INPUT = "results/pb/pb_significance.csv" if config["response_surface"]["from_screening"] else []
# The target-reach check (screening.smk) gates the design when it can say something: when a
# response-surface factor was screened (always so with from_screening).
_RS = config["response_surface"]
REACH_INPUT = ["results/pb/target_reach.json"] if config["screening"]["check_target"] and (
    _RS["from_screening"] or set(_RS.get("factors") or []) & set(PB_NAMES)) else []


checkpoint bbd_setup:  # a checkpoint: the runs are judged against the design it wrote
    input:
        screen=SCREEN_INPUT,
        reach=REACH_INPUT,
    output:
        factors="results/bbd/factors.csv",
        design="results/bbd/design.csv",
    params:
        stage="bbd",
        names=lambda wc: bbd_names(),
        tables=lambda wc: stage_digest(config, "bbd", bbd_names()),  # rerun when they change
    log:
        "logs/bbd/setup.log",
    script:
        "../scripts/stage_setup.py"


rule bbd_collect:
    input:
        factors="results/bbd/factors.csv",
        design="results/bbd/design.csv",
        results=bbd_results,
    output:
        runs="results/bbd/runs.csv",
        detail="results/bbd/runs_detail.csv",
        table=report("results/bbd/table5_bbd_runs.csv", caption="../report/table5.rst", category="3. Response surface (BBD)"),
        table_md="results/bbd/table5_bbd_runs.md",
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
