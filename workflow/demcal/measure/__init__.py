# Measurements on the simulation's output files (pure numpy/pandas: no OpenCV, no YADE).

# The angle summary every pile measurement reports (geometric planes, rendered views).
ANGLE_KEYS = ("angle_deg", "angle_left_deg", "angle_right_deg", "spread_deg")


def angle_summary(result) -> dict:
    return {k: getattr(result, k) for k in ANGLE_KEYS}
