"""The synthetic truth the sequential-calibration tests share: a known mean response over two coded
factors plus the seed spread measured at the tiny profile (sd 6 deg, docs/calibration.md)."""
from __future__ import annotations

import numpy as np

TARGET = 37.36          # deg, the measured angle of repose
NOISE_SD = 6.0          # deg, one run's seed-to-seed spread at tiny
BOUNDS = [[-1.0, 1.0], [-1.0, 1.0]]


def angle(X):
    """True mean angle (deg) at coded settings X (n, 2) or one setting (2,)."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    return 37.0 + 6.0 * X[:, 0] - 4.0 * X[:, 1] + 2.0 * X[:, 0] * X[:, 1]


def bending(X):
    """True mean bending strength (kPa) of the mat: a second response, other gradient direction."""
    X = np.atleast_2d(np.asarray(X, dtype=float))
    return 51.0 + 5.0 * X[:, 0] + 8.0 * X[:, 1] - 3.0 * X[:, 0] ** 2


BENDING_NOISE_SD = 5.0  # kPa, one mat's seed spread (the bending runs' 5-11 kPa at tiny)
