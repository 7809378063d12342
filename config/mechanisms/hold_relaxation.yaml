# The default study with the candidate mechanism `hold_relaxation` at its schema defaults
# (alpha 0.3, tau 10 s lab time): contact forces relax during the mat test's hold
# (docs/mechanisms.md). Everything else from config/config.yaml.
extends: config/config.yaml
contact:
  mechanisms: [hertz_mindlin, jkr_adhesion, rolling_constant_torque, hold_relaxation]
