"""The twin's instruments: a camera that photographs a rendered pile as a lab camera would, and a
load cell + logger that record a simulated curve as a testing machine would. Seeded: the same rng
gives the same pictures and curves.

Camera (the degradations tests/recordings/test_photo_profile.py shows the photo measurement
survives): a white margin, a tilt of 1-2 deg either way, lighting falling 15-35 % across the
picture in a random direction, grey-level sensor noise, JPEG at quality 70-90. The photo keeps its
scale (mm_per_px); the floor is no image row any more, so the photo is levelled when measured.

Load cell: Gaussian noise of a fixed share of the curve's peak on the force (stress), the
displacement exact (the crosshead encoder is far finer). Logger: one sample per `lab_dt_s` of lab
time. The simulation runs its press, unload and pin faster than the lab and squeezes the 60 s hold
into a short simulated one, so each phase's lab clock is its own (`clock` = lab seconds per
simulated second); `time_s` stays on the simulation's clock, the one the diagnosis compares with.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import cv2
import numpy as np
import pandas as pd

MARGIN_PX = 40  # room for the tilt, like a photo framed with a margin
DARK_LEVEL = 20  # grey level the lighting falls towards (the test's model)


@dataclass(frozen=True)
class Shot:
    tilt_deg: float
    lighting_drop: float  # share of brightness lost across the picture
    lighting_direction_deg: float
    noise_grey: float  # sd of the sensor noise, grey levels
    jpeg_quality: int

    def to_dict(self) -> dict:
        return asdict(self)


def draw_shot(rng: np.random.Generator) -> Shot:
    return Shot(tilt_deg=float(rng.choice([-1, 1]) * rng.uniform(1.0, 2.0)),
                lighting_drop=float(rng.uniform(0.15, 0.35)),
                lighting_direction_deg=float(rng.uniform(0, 360)),
                noise_grey=2.0, jpeg_quality=int(rng.integers(70, 91)))


def take_photo(img: np.ndarray, shot: Shot, rng: np.random.Generator) -> bytes:
    """A rendered pile (dark on white, uint8) -> the JPEG bytes a camera would give."""
    im = cv2.copyMakeBorder(img, MARGIN_PX, MARGIN_PX, MARGIN_PX, MARGIN_PX, cv2.BORDER_CONSTANT, value=255)
    rows, cols = im.shape
    rot = cv2.getRotationMatrix2D((cols / 2, rows / 2), shot.tilt_deg, 1.0)
    im = cv2.warpAffine(im, rot, (cols, rows), flags=cv2.INTER_LINEAR, borderValue=255).astype(float)
    yy, xx = np.mgrid[0:rows, 0:cols]
    a = np.radians(shot.lighting_direction_deg)
    proj = (xx / cols - 0.5) * np.cos(a) + (yy / rows - 0.5) * np.sin(a)
    proj = (proj - proj.min()) / max(np.ptp(proj), 1e-12)  # 0 on the lit side, 1 on the far side
    gain = 1.0 - shot.lighting_drop * proj
    im = im * gain + DARK_LEVEL * (1 - gain) + rng.normal(0.0, shot.noise_grey, im.shape)
    ok, buf = cv2.imencode(".jpg", np.clip(np.rint(im), 0, 255).astype(np.uint8),
                           [cv2.IMWRITE_JPEG_QUALITY, shot.jpeg_quality])
    if not ok:
        raise RuntimeError("OpenCV could not encode the JPEG")
    return buf.tobytes()


def _sample(t: np.ndarray, step: float) -> np.ndarray:
    n = int(np.floor((t[-1] - t[0]) / step)) + 1
    return t[0] + step * np.arange(max(n, 1))


def log_compression(curve, *, lab_dt_s: float, press_clock: float, hold_clock: float,
                    noise_share: float, rng: np.random.Generator) -> pd.DataFrame:
    """A CompressionCurve (phases press/hold/unload, simulated time) as the machine logs it:
    time_s, displacement_m, force_N, phase."""
    parts = []
    for name, clock in (("press", press_clock), ("hold", hold_clock), ("unload", press_clock)):
        sel = np.asarray(curve.phase) == name
        if sel.sum() < 2:
            continue
        t, d, f = (np.asarray(a, float)[sel] for a in (curve.time_s, curve.displacement_m, curve.force_N))
        ts = _sample(t, lab_dt_s / clock)
        parts.append(pd.DataFrame({"time_s": ts, "displacement_m": np.interp(ts, t, d),
                                   "force_N": np.interp(ts, t, f), "phase": name}))
    df = pd.concat(parts, ignore_index=True)
    df = df[df["time_s"] > df["time_s"].cummax().shift(fill_value=-np.inf)].reset_index(drop=True)  # a shared instant once
    # the ram is driven: keep its travel monotonic against float jitter of the interpolation
    for name, acc in (("press", np.maximum.accumulate), ("unload", np.minimum.accumulate)):
        sel = df["phase"] == name
        df.loc[sel, "displacement_m"] = acc(df.loc[sel, "displacement_m"].to_numpy())
    df["force_N"] += rng.normal(0.0, noise_share * float(np.abs(df["force_N"]).max()), len(df))
    return df


def log_bending(curve, *, step_m: float, noise_share: float, rng: np.random.Generator) -> pd.DataFrame:
    """A BendingCurve as the machine logs it at constant pin speed: one sample per step_m of pin
    travel (lab pin speed x lab_dt_s); displacement_m, stress_Pa."""
    d, s = np.asarray(curve.displacement_m, float), np.asarray(curve.stress_Pa, float)
    d = np.maximum.accumulate(d)
    keep = np.r_[True, np.diff(d) > 0]  # np.interp needs increasing abscissae
    ds = _sample(d[keep], step_m)
    ss = np.interp(ds, d[keep], s[keep])
    return pd.DataFrame({"displacement_m": ds,
                         "stress_Pa": ss + rng.normal(0.0, noise_share * float(np.abs(ss).max()), ds.size)})
