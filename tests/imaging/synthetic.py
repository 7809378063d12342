"""Synthetic test inputs with known angles (drawn from geometry, never from the code under test)."""
from __future__ import annotations

import math

import cv2
import numpy as np
import pandas as pd

BG, FG = 210, 40


def trapezoid_image(angle_left, angle_right, *, width=1400, rows=700, floor=600, apex_col=700.0,
                    height_px=300.0, plateau_px=0.0, noise=25.0, seed=0, table=False):
    """Dark pile (trapezoid, or triangle if plateau_px=0) on light background, Gaussian noise.

    The pile occupies rows floor-height_px .. floor (the floor is the bottom edge of row `floor`).
    With table=True a dark band (the table) fills everything below the floor row.
    """
    img = np.full((rows, width), BG, np.float64)
    img_u8 = img.astype(np.uint8)
    top = floor + 1 - height_px  # pixel-edge coordinates: the floor is the line floor + 1
    xl = apex_col - plateau_px / 2 - height_px / math.tan(math.radians(angle_left))
    xr = apex_col + plateau_px / 2 + height_px / math.tan(math.radians(angle_right))
    pts = np.array([[xl, floor + 1], [apex_col - plateau_px / 2, top], [apex_col + plateau_px / 2, top], [xr, floor + 1]])
    # OpenCV puts integer coordinates at pixel centres: edge coordinate e -> e - 0.5
    cv2.fillPoly(img_u8, [np.rint((pts - 0.5) * 256).astype(np.int32)], FG, lineType=cv2.LINE_AA, shift=8)
    if table:
        img_u8[floor + 1:, :] = FG
    rng = np.random.default_rng(seed)
    return np.clip(img_u8 + rng.normal(0.0, noise, img_u8.shape), 0, 255).astype(np.uint8)


def sphere_cone(alpha_deg, *, base_radius=0.1, radius=0.002, fill=0.55, seed=1,
                rolled_out=400, alpha_left_deg=None):
    """Random sphere centres filling a cone of half-angle-from-floor alpha_deg on the floor z = 0.

    The centres fill the cone, so the sphere tops form the same cone raised by one radius.
    A ring of single spheres lies on the floor outside the base (particles that rolled out).
    alpha_left_deg: a different slope for x < 0 (both sides share the apex height).
    """
    rng = np.random.default_rng(seed)
    a_r = math.radians(alpha_deg)
    a_l = math.radians(alpha_left_deg if alpha_left_deg is not None else alpha_deg)
    height = base_radius * math.tan(a_r)
    r_left = height / math.tan(a_l)
    r_max = max(base_radius, r_left)
    volume = math.pi * r_max**2 * height / 3
    n = int(fill * volume / (4 / 3 * math.pi * radius**3))
    chunks, count = [], 0
    while count < n:
        p = rng.uniform([-r_max, -r_max, 0.0], [r_max, r_max, height], (n, 3))
        rho = np.hypot(p[:, 0], p[:, 1])
        tan = np.where(p[:, 0] < 0, math.tan(a_l), math.tan(a_r))
        p = p[p[:, 2] <= height - rho * tan]
        chunks.append(p)
        count += len(p)
    c = np.concatenate(chunks)[:n]
    c[:, 2] += radius  # spheres rest on the floor
    theta = rng.uniform(0, 2 * math.pi, rolled_out)
    rr = r_max * np.sqrt(rng.uniform(1.0, 1.3**2, rolled_out))
    floor_layer = np.c_[rr * np.cos(theta), rr * np.sin(theta), np.full(rolled_out, radius)]
    c = np.vstack([c, floor_layer])
    return pd.DataFrame({
        "id": np.arange(len(c)), "x": c[:, 0], "y": c[:, 1], "z": c[:, 2], "radius": radius,
        "material": "RRS", "clump_id": -1,
    })
