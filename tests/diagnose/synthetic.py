"""Synthetic piles and curves with seed-like noise and a bias where the test puts it (pure numpy)."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
from scipy.ndimage import gaussian_filter1d

H, TAN = 0.075, math.tan(math.radians(37.0))  # pile height (m), flank slope
NOISE_M = 0.001  # height noise of a profile, m
CORR_PX = 5  # noise correlation length in samples (0.4 mm each): about a particle (2 mm), like a real surface


def smooth_noise(rng, n, sd, corr):
    z = gaussian_filter1d(rng.normal(size=n), corr, mode="wrap")
    return sd * z / z.std()


def profile(rng, *, crest_bias_m=0.0, flank_wave_m=0.0):
    """A rounded cone with correlated height noise and a random lateral offset.
    crest_bias_m: added where the true height is above 90 % of H (tapered from 86 %).
    flank_wave_m: one sine period over the lower flank (15-50 % of H) (a shape change with zero mean there)."""
    r = np.arange(-0.13, 0.13, 0.0004) + rng.uniform(-0.005, 0.005)
    s = np.abs(r - r.mean())
    h = np.maximum(0.0, H - s * TAN)
    h = np.minimum(h, H - 0.004 * (1 - np.exp(-h / 0.004)))  # slightly rounded crest
    frac = h / H
    h = h + crest_bias_m * np.clip((frac - 0.86) / 0.04, 0, 1)
    lower = (frac > 0.15) & (frac < 0.5)
    h = h + flank_wave_m * lower * np.sin(2 * np.pi * (frac - 0.15) / 0.35)
    h = h + smooth_noise(rng, r.size, NOISE_M, CORR_PX) * (h > 0)
    return SimpleNamespace(r_m=r, h_m=np.maximum(h, 0.0))


def compression(rng, *, decay=0.06, n=400):
    """press to 20 kN (exponential stiffening), 60 s hold with relaxation, unload with springback."""
    k = rng.normal(1.0, 0.03)
    dmax = 0.030 * rng.normal(1.0, 0.01)
    d_p = np.linspace(0, dmax, n)
    f_p = 20000 * np.expm1(4 * d_p / dmax) / np.expm1(4) * k ** (d_p / dmax)
    t_p = d_p / 0.0016667
    t_h = t_p[-1] + np.linspace(0.2, 60, n // 2)
    a = decay * rng.normal(1.0, 0.05)
    f_h = f_p[-1] * (1 - a * (1 - np.exp(-(t_h - t_p[-1]) / 15)))
    sb = 0.004 * rng.normal(1.0, 0.04)
    d_u = dmax - np.linspace(0.0001, sb * 1.2, n // 2)
    f_u = f_h[-1] * np.clip((d_u - (dmax - sb)) / sb, 0, 1) ** 1.5
    t_u = t_h[-1] + (dmax - d_u) / 0.0016667
    t = np.concatenate([t_p, t_h, t_u])
    d = np.concatenate([d_p, np.full(t_h.size, dmax), d_u])
    f = np.concatenate([f_p, f_h, f_u]) * (1 + 0.003 * rng.normal(size=t.size))
    phase = np.array(["press"] * n + ["hold"] * (n // 2) + ["unload"] * (n // 2), dtype=object)
    return SimpleNamespace(time_s=t, displacement_m=d, force_N=f, phase=phase)


def bending(rng, *, soft=1.0, n=300):
    """Stress rising (rounded) to a ~51 kPa peak at 4 mm, then softening; soft scales the softening slope."""
    peak = 51000 * rng.normal(1.0, 0.03)
    dp = 0.004 * rng.normal(1.0, 0.02)
    d = np.linspace(0, 0.008, n)
    pre = peak * np.sin(np.pi / 2 * np.clip(d / dp, 0, 1))
    post = peak * (1 - 60.0 * soft * rng.normal(1.0, 0.05) * (d - dp))
    s = np.where(d <= dp, pre, np.maximum(post, 0.0))
    return SimpleNamespace(displacement_m=d, stress_Pa=s * (1 + 0.004 * rng.normal(size=n)))
