# Mismatch diagnosis (docs/diagnosis.md, "Diagnosing"): `demcal diagnose` on the recordings folder
# that config diagnosis.recordings names, against the final setting (the refine stage's
# calibrated/levels.json, else the optimum). `snakemake -j2 diagnose`; part of the default target
# when the recordings are set. Its runs go to results/diagnosis_cache/, which is not an output:
# Snakemake does not delete it before a rerun, so a rerun pays only for settings it has not seen.

DIAGNOSIS = config.get("diagnosis") or {}
DIAGNOSIS_RECORDINGS = str(from_root(DIAGNOSIS["recordings"])) if DIAGNOSIS.get("recordings") else None
DIAGNOSIS_LEVELS = ("results/calibrated/levels.json" if config["calibration"]["refine"]
                    else "results/optimum/optimum.json")
DIAGNOSIS_TARGETS = ["results/diagnosis/diagnosis.json"] if DIAGNOSIS_RECORDINGS else []


def diagnosis_recordings(wildcards):
    if DIAGNOSIS_RECORDINGS is None:
        raise WorkflowError("the diagnose target needs config diagnosis.recordings: name a recordings folder "
                            "(docs/recordings.md), e.g. --config diagnosis='{recordings: recordings/paper}' or a "
                            "`diagnosis:` section in the study config")
    return {"recordings": str(Path(DIAGNOSIS_RECORDINGS) / "recordings.yaml")}


def _listed(option, values):
    return f"{option} {' '.join(values)}" if values else ""


rule diagnose:
    input:
        unpack(diagnosis_recordings),
        levels=DIAGNOSIS_LEVELS,
        code=sorted(set(YADE_CODE["repose"] + YADE_CODE["bending"])),
    output:
        diagnosis="results/diagnosis/diagnosis.json",
        summary=report("results/diagnosis/summary.txt", caption="../report/diagnosis_summary.rst",
                       category="6. Diagnosis"),
        misfit=report("results/diagnosis/misfit.png", caption="../report/diagnosis_misfit.rst",
                      category="6. Diagnosis"),
        figures=report(directory("results/diagnosis/figures"), patterns=["{name}.png"],
                       caption="../report/diagnosis_figures.rst", category="6. Diagnosis"),
    params:
        profile=PROFILE,
        seeds=DIAGNOSIS.get("seeds", 3),
        seed_base=DIAGNOSIS.get("seed_base", 101),
        choices=" ".join(x for x in (_listed("--mechanisms", DIAGNOSIS.get("mechanisms")),
                                     _listed("--parameters", DIAGNOSIS.get("parameters"))) if x),
        refit_steps=DIAGNOSIS.get("refit_steps", 2),
        out=lambda wc, output: str(Path(output.diagnosis).parent),
        cache="results/diagnosis_cache",
    log:
        "logs/diagnosis/diagnose.log",
    threads: 2
    resources:
        mem_mb=4000,
    shell:
        "OMP_NUM_THREADS=1 {DEMCAL} diagnose --recordings $(dirname {input.recordings}) --out {params.out} "
        "--config {STUDY_CONFIG} --profile {params.profile} --levels {input.levels} --seeds {params.seeds} "
        "--seed-base {params.seed_base} --cache {params.cache} --jobs {threads} --refit-steps {params.refit_steps} "
        "{params.choices} > {log} 2>&1"
