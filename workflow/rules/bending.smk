# Bending verification (paper's second check): `demcal bending` at the final setting (bending_run:
# simulation.smk; the refine stage's calibrated/levels.json when it runs, else the optimum.json the
# repose verification reads) for each of verification.bending.seeds, then one summary.
# Off (no jobs) when verification.bending.enabled is false, e.g. for a sand that forms no mat.
# The measured curve is read by the summary only: adding or changing it reruns no simulation.


rule bending_summary:
    input:
        unpack(lambda wc: {"measured_curve": MEASURED_CURVE} if MEASURED_CURVE else {}),
        levels=BENDING_LEVELS,
        results=expand("results/bending/runs/{seed}/result.json", seed=BENDING_SEEDS),
        curves=expand("results/bending/runs/{seed}/bending.csv", seed=BENDING_SEEDS),
        mats=expand("results/bending/runs/{seed}/mat.png", seed=BENDING_SEEDS),
    output:
        summary="results/bending/summary.json",
        runs="results/bending/runs.csv",
        curves=report("results/bending/curves.png", caption="../report/bending_curves.rst",
                      category="5. Verification", subcategory="bending"),
        mats=report("results/bending/mats.png", caption="../report/bending_mats.rst",
                    category="5. Verification", subcategory="bending"),
    params:
        seeds=BENDING_SEEDS,
        profile=PROFILE,
        setting=BENDING_SETTING,
        measured_peak=config["bending_test"].get("measured_strength_Pa") if BENDING_ON else None,
        paper_simulated=config["bending_test"].get("paper_simulated_strength_Pa") if BENDING_ON else None,
    log:
        "logs/bending/summary.log",
    script:
        "../scripts/bending_summary.py"
