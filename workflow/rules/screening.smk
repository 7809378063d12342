# Plackett-Burman screen: the design, its runs collected (pb_run: simulation.smk), the significance analysis.


checkpoint pb_setup:  # a checkpoint: the runs are judged against the design it wrote
    output:
        factors="results/pb/factors.csv",
        design="results/pb/design.csv",
    params:
        stage="pb",
        names=PB_NAMES,
        tables=stage_digest(config, "pb", PB_NAMES),  # rerun when they change
    log:
        "logs/pb/setup.log",
    script:
        "../scripts/stage_setup.py"


rule pb_collect:
    input:
        factors="results/pb/factors.csv",
        design="results/pb/design.csv",
        results=expand("results/pb/runs/{run}/result.json", run=PB_RUNS),
    output:
        runs="results/pb/runs.csv",
        detail="results/pb/runs_detail.csv",
        table=report("results/pb/table2_pb_runs.csv", caption="../report/table2.rst", category="2. Screening (PB)"),
        table_md="results/pb/table2_pb_runs.md",
    params:
        measure=MEASURE,
        response=RESPONSE,
        stage="pb",
    log:
        "logs/pb/collect.log",
    script:
        "../scripts/collect_runs.py"


checkpoint pb_analysis:
    input:
        runs="results/pb/runs.csv",
        factors="results/pb/factors.csv",
    output:
        significance="results/pb/pb_significance.csv",
        summary="results/pb/pb_summary.json",
        pareto=report("results/pb/pb_pareto.png", caption="../report/pb_pareto.rst", category="2. Screening (PB)"),
        half_normal=report("results/pb/pb_half_normal.png", caption="../report/pb_half_normal.rst", category="2. Screening (PB)"),
        table3=report("results/pb/table3_pb_significance.csv", caption="../report/table3.rst", category="2. Screening (PB)"),
        table3_md="results/pb/table3_pb_significance.md",
        selected="results/pb/selected_factors.json",
    params:
        response=RESPONSE,
    log:
        "logs/pb/analysis.log",
    script:
        "../scripts/pb_analysis.py"


# Before the Box-Behnken design is spent: stop when the screen shows the target out of its box's
# reach (demcal.calibrate.reach). Only asked when a response-surface factor was screened.
rule target_reach:
    input:
        runs="results/pb/runs.csv",
        factors="results/pb/factors.csv",
        significance="results/pb/pb_significance.csv",  # the checkpoint bbd_names() may read (from_screening)
    output:
        "results/pb/target_reach.json",
    params:
        names=lambda wc: bbd_names(),
        target=config["optimisation"]["target_deg"],
        response=RESPONSE,
        profile=PROFILE,
    log:
        "logs/pb/target_reach.log",
    script:
        "../scripts/target_reach.py"


rule piles:
    input:
        detail="results/{stage}/runs_detail.csv",
    output:
        report("results/{stage}/piles.png", caption="../report/piles.rst", category="6. Pile images", subcategory="{stage}"),
    params:
        measure=MEASURE,
    log:
        "logs/{stage}/piles.log",
    script:
        "../scripts/pile_montage.py"
