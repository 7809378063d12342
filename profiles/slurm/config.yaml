# Workflow profile for snakemake-executor-plugin-slurm (optional extra: pip install -e '.[slurm]',
# best in its own venv: once installed, every snakemake start runs `scontrol show config`).
#   snakemake --workflow-profile profiles/slurm --configfile config/tiny.yaml
# Simulation rules (pb_run, bbd_run, verify_run, bending_run, conv_run) become SLURM jobs of 1 CPU; the statistics rules
# are `localrules` (each SLURM job costs ~20 s of scheduling). Without an accounting database the
# plugin waits forever unless it polls squeue.
executor: slurm
jobs: 20
slurm-status-command: squeue
latency-wait: 60
keep-going: true
rerun-incomplete: true
default-resources:
  slurm_partition: debug
  runtime: 60
  mem_mb: 2000
  cpus_per_task: 1
