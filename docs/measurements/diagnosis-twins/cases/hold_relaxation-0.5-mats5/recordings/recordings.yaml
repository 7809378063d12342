source: 'demcal twin, seed 13: synthetic recordings simulated in YADE at profile tiny'
notes: 5 piles photographed at 0.25 mm/px (tilted camera, uneven light, JPEG); angles
  are the piles' geometric angles; 5 mats, curves logged at 10 Hz lab time with load-cell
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
    - 30.37
    - 33.71
    - 33.41
    - 43.67
    - 39.32
compression:
  settings:
    ram_speed_m_s: 0.0016667
    max_force_N: 20000.0
    hold_time_s: 60.0
  curves:
  - compression_1.csv
  - compression_2.csv
  - compression_3.csv
  - compression_4.csv
  - compression_5.csv
bending:
  strength_Pa:
    repeats:
    - 41300.6
    - 47001.2
    - 48305.4
    - 45097.6
    - 26207.0
  curves:
  - bending_1.csv
  - bending_2.csv
  - bending_3.csv
  - bending_4.csv
  - bending_5.csv
