"""Calibration after the response surface: the verification-driven refinement rule (`refine`)."""
