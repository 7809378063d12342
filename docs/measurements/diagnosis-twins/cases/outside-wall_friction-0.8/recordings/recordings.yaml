source: 'demcal twin, seed 10: synthetic recordings simulated in YADE at profile tiny'
notes: 5 piles photographed at 0.25 mm/px (tilted camera, uneven light, JPEG); angles
  are the piles' geometric angles; 3 mats, curves logged at 10 Hz lab time with load-cell
  noise of 0.50% of the peak
pile:
  photos:
  - file: pile_1.jpg
    mm_per_px: 0.25
  - file: pile_2.jpg
    mm_per_px: 0.25
  - file: pile_3.jpg
    mm_per_px: 0.25
  - file: pile_4.jpg
    mm_per_px: 0.25
  - file: pile_5.jpg
    mm_per_px: 0.25
  angle_deg:
    repeats:
    - 46.03
    - 40.6
    - 41.05
    - 51.25
    - 46.83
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
    - 63191.1
    - 41381.7
    - 44372.2
  curves:
  - bending_1.csv
  - bending_2.csv
  - bending_3.csv
