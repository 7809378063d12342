# The CI-sized study with every Box-Behnken point run twice (seed blocks): what the blocked ANOVA shows.
extends: config/tiny.yaml   # snakemake -j2 --configfile config/research/tiny_replicates2.yaml
response_surface:
  replicates: 2
