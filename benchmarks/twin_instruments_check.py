"""The twin's camera and load cell on finished real runs (no simulation): does a photographed pile
measure like the exact render, and does a logged curve keep its peak and load as a recording?

    PYTHONPATH=workflow .venv/bin/python benchmarks/twin_instruments_check.py RUN_DIR ...

RUN_DIR: demcal repose / demcal bending output folders (told apart by their files). Per pile, two
camera shots (seeded): angle of the photo (levelled) against the render with its exact floor, and
the tilt found against the tilt made. Per mat: points per phase after logging, the logged peak
against the run's strength, and whether demcal.recordings loads both curves.
"""
from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np

from demcal.diagnose.instruments import draw_shot, log_bending, log_compression, take_photo
from demcal.errors import UserError
from demcal.diagnose.simulated import load_bending_run, pile_photo, run_kind
from demcal.imaging.profile import pile_profile
from demcal.imaging.render import front_view_floor_row
from demcal.measure.particles import load_particles
from demcal.recordings.curves import load_bending_curve, load_compression_curve

PX = 0.25e-3  # m per pixel, the twin's default
LAB_RAM_SPEED, LAB_PIN_SPEED, LAB_DT = 1.6667e-3, 1.6667e-4, 0.1  # config/config.yaml's lab speeds, 10 Hz


def pile(folder: Path, rng) -> list[str]:
    img = pile_photo(load_particles(folder / "yade" / "particles.csv"), PX)
    exact = pile_profile(img, pixel_size_m=PX, floor_row=front_view_floor_row(img))
    out = []
    for _ in range(2):
        shot = draw_shot(rng)
        photo = cv2.imdecode(np.frombuffer(take_photo(img, shot, rng), np.uint8), cv2.IMREAD_UNCHANGED)
        p = pile_profile(photo, pixel_size_m=PX)
        out.append(f"{folder}: angle {exact.angle_deg:.2f} -> photo {p.angle_deg:.2f} deg "
                   f"(diff {p.angle_deg - exact.angle_deg:+.2f}); tilt made {shot.tilt_deg:+.2f}, "
                   f"removed {p.tilt_deg:+.2f} (error {shot.tilt_deg + p.tilt_deg:+.2f})")
    return out


def mat(folder: Path, rng) -> list[str]:
    run = load_bending_run(folder)
    b = json.loads((folder / "result.json").read_text())["parameters"]["bending"]
    c = log_compression(run.compression, lab_dt_s=LAB_DT, press_clock=b["ram_speed"] / LAB_RAM_SPEED,
                        hold_clock=b["lab_hold_time"] / b["hold_time"], noise_share=0.005, rng=rng)
    s = log_bending(run.bending, step_m=LAB_PIN_SPEED * LAB_DT, noise_share=0.005, rng=rng)
    with tempfile.TemporaryDirectory() as d:
        c.to_csv(Path(d) / "c.csv", index=False)
        s.to_csv(Path(d) / "b.csv", index=False)
        load_compression_curve(Path(d) / "c.csv")
        load_bending_curve(Path(d) / "b.csv")
    return [f"{folder}: points {c.groupby('phase', sort=False).size().to_dict()}, bending {len(s)}; peak "
            f"{run.strength_Pa:.0f} -> logged {s.stress_Pa.max():.0f} Pa "
            f"({s.stress_Pa.max() / run.strength_Pa - 1:+.2%}); both curves load"]


def main(argv) -> int:
    rng = np.random.default_rng(5)
    for f in map(Path, argv):
        try:
            kind = run_kind(f)
        except UserError as exc:
            print(f"{f}: skipped ({exc})")
            continue
        print("\n".join(pile(f, rng) if kind == "repose" else mat(f, rng)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
