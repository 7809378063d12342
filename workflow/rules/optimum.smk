# Choose one of the target-hitting optima (config optimisation.choose) and list the alternatives;
# the verification runs read its levels from optimum.json.


rule optimum:
    input:
        solutions="results/optimum/optimum_solutions.csv",
        factors="results/bbd/factors.csv",
        note="results/optimum/optimum_note.txt",
    output:
        optimum="results/optimum/optimum.json",
        table=report("results/optimum/solutions.csv", caption="../report/optimum.rst", category="4. Optimum"),
        table_md="results/optimum/solutions.md",
    params:
        choose=config["optimisation"]["choose"],
        target=config["optimisation"]["target_deg"],
    log:
        "logs/optimum/optimum.log",
    script:
        "../scripts/optimum.py"
