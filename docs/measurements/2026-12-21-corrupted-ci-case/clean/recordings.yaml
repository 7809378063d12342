source: 'demcal twin, seed 31: synthetic recordings simulated in YADE at profile tiny'
notes: no pile recorded; 3 mats, curves logged at 10 Hz lab time with load-cell noise
  of 0.50% of the peak
compression:
  settings:
    ram_speed_m_s: 0.0016667
    max_force_N: 20000.0
    hold_time_s: 60.0
  curves:
  - compression_1.csv
  - compression_2.csv
  - compression_3.csv
bending:
  strength_Pa:
    repeats:
    - 42618.1
    - 34885.6
    - 35327.6
  curves:
  - bending_1.csv
  - bending_2.csv
  - bending_3.csv
