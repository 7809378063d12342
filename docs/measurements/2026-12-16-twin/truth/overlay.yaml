# demcal twin: the hidden model, re-tuned
extends: config/config.yaml
contact:
  mechanisms:
  - hertz_mindlin
  - jkr_adhesion
  - rolling_constant_torque
  - name: agglomerates
    lump_fraction: 0.4
