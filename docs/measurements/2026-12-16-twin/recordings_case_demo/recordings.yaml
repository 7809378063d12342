source: 'demcal twin, seed 1: synthetic recordings simulated in YADE at profile tiny'
notes: 3 piles photographed at 0.25 mm/px (tilted camera, uneven light, JPEG); angles
  are the piles' geometric angles; curves logged at 10 Hz lab time with load-cell
  noise of 0.50% of the peak
pile:
  photos:
  - file: pile_1.jpg
    mm_per_px: 0.25
  - file: pile_2.jpg
    mm_per_px: 0.25
  - file: pile_3.jpg
    mm_per_px: 0.25
  angle_deg:
    repeats:
    - 26.93
    - 36.0
    - 36.24
