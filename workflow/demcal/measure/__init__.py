# Measurements on the simulation's output files (pure numpy/pandas: no OpenCV, no YADE).
