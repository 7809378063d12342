# What the reference paper prints (shared/paper/000_cd8c72ad25e7b108.txt; numbers also in
# config/paper/study.yaml). SI units. The paper prints no photo, no curve data and no individual
# repeat, so this folder holds scalars only: nothing here is invented, and a diagnosis on it can
# compare only means (the recorded replicate noise is unknown; see docs/recordings.md).
source: "Parameter calibration for simulation of Gentiana seedling substrate based on DEM (the reference study)"
notes: >-
  No pile photo, compression curve or bending curve is printed (Fig. 4 and Fig. 6 are pictures
  without data), so there are none here.
pile:
  angle_deg:
    mean: 37.36
    n: 5          # "The measurement was repeated for 5 times, and the average repose angle ... was 37.36"
    sd: null      # the 5 individual repeats and their spread are not printed
    notes: cylinder lifting at 100 mm/min; front-view photo binarised, edge contour, straight-line fit
compression:
  settings:       # the lab's control settings ("ram speed of 100 mm/min, the pressure of 20 kN, and the retention time of 60 s")
    ram_speed_m_s: 0.0016667   # 100 mm/min
    max_force_N: 20000         # 20 kN
    hold_time_s: 60
  notes: no force-displacement curve is printed
bending:
  strength_Pa:
    mean: 51009   # "the measured value of 51,009 Pa" (peak of the bending stress curve)
    n: null       # the number of bending repeats is not printed
    sd: null
  notes: Fig. 6 shows measured and simulated stress-displacement curves as a picture only (R2 = 0.97609 between them); no data points
