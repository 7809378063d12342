# Convergence of the lift speed at near-real adhesion (docs/profiles-and-convergence.md):
#   snakemake -j2 convergence --configfile config/research/convergence_near_real.yaml
# (in a separate clone: it writes results/convergence/ like the committed study).
# The profile (a candidate for a converged one) is tiny's geometry and numerics with the
# stiffness and adhesion rule that matched the real stiffness at Table 1's centre (k = 10,
# keep_separation_work: within 0.11 deg on 4 of 5 seeds), lifted 30x faster than the lab; the
# ladder lifts it 3.3x, 10x and 30x slower (factors 10, 3 and 1 = the lab's 100 mm/min). Seeds
# 101, 103, 104: a factor-3 run costs ~30 min of one core (1,741-1,877 s of CPU measured), a
# factor-1 run 1.56 h (5,611-5,671 s). Result: docs/measurements/2026-12-13-near-real-lift-ladder.md.
extends: config/config.yaml
profiles:
  candidate: {particle_scale: 1.0, geometry_scale: 0.7, stiffness_reduction: 10, lift_speed_factor: 30,
              adhesion_under_stiffness_reduction: keep_separation_work,
              dt_safety: 0.3, settle_max_time: 1.5, rest_max_time: 2.0, rest_speed_fraction: 0.1,
              rest_moving_fraction: 0.02}
# time limit of one run (resources.runtime; SLURM's --time): the base ran 283 s wall on a loaded
# machine; each rung gets this times its cost (demcal.convergence.cost_multiplier: 30x at factor 1)
job_runtime_min: {candidate: 10}
convergence:
  profiles: [candidate]
  seeds: [101, 103, 104]
  refine_by: {particle_scale: null, dt_safety: null, stiffness_reduction: null,
              lift_speed_factor: [0.3333333333, 0.1, 0.0333333333]}
