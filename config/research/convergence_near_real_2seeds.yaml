# The near-real lift ladder (config/research/convergence_near_real.yaml, factors 30, 10, 3, 1) on the two
# seeds whose lab-speed (factor 1) run finished on 2026-12-14: seed 104's was stopped for time
# (~2 h of one core a run). docs/measurements/2026-12-14-lab-speed-rung.md quotes its table:
#   snakemake -j2 convergence --configfile config/research/convergence_near_real_2seeds.yaml
# (in the clone that ran the 3-seed ladder: every run of it is reused, only the table is redone).
extends: config/research/convergence_near_real.yaml
convergence:
  seeds: [101, 103]
