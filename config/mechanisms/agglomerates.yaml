# The default study with the candidate mechanism `agglomerates` at its schema defaults
# (10 % of the sphere particles in bonded lumps of 4, 10 mN bonds): the poured samples of the
# repose and mat tests hold lumps (docs/mechanisms.md). Everything else from config/config.yaml.
extends: config/config.yaml
contact:
  mechanisms: [hertz_mindlin, jkr_adhesion, rolling_constant_torque, agglomerates]
