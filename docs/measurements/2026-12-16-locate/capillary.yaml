# The default study with liquid bridges switched on (docs/mechanisms.md#capillary_bridges): the
# "concealed effect" of the locate demonstration. Wettest end of the documented ranges (contact
# angle 0, mobile share 0.3), so the effect is as large as the mechanism allows.
extends: config/config.yaml
contact:
  mechanisms: [hertz_mindlin, jkr_adhesion, rolling_constant_torque,
               {name: capillary_bridges, moisture_content: 0.07, mobile_liquid_share: 0.3, contact_angle_deg: 0.0}]
