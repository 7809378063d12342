"""A twin's pile photos against the renders of the same runs, segment by segment (no simulation):
does the lab camera (tilt, light, JPEG, levelled back) leave the diagnosis' pile segments as the
exact render gives them? Prints, per case, the mean photo - render difference of every pile
segment beside the pile-to-pile spread of that segment.

    PYTHONPATH=workflow .venv/bin/python benchmarks/twin_photo_segments.py CASE ... \\
        [--bench results/benchmarks/diagnosis_twins]

CASE: a twins-benchmark case with its truth file and its twin's run folders (the truth's
`runs.piles`) still on this machine.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from demcal.diagnose.pile import pile_segments
from demcal.diagnose.simulated import profile_of_particles
from demcal.imaging.pile_image import read_image
from demcal.imaging.profile import pile_profile
from demcal.measure.particles import load_particles


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--bench", type=Path, default=Path("results/benchmarks/diagnosis_twins"))
    a = ap.parse_args(argv)
    for case in a.cases:
        truth = json.loads((a.bench / "truth" / f"{case}.json").read_text())
        px = truth["camera"]["mm_per_px"] * 1e-3
        rendered, photographed = [], []
        for i, run in enumerate(truth["runs"]["piles"], 1):
            rendered.append(profile_of_particles(load_particles(Path(run) / "yade" / "particles.csv"), px))
            photo = a.bench / "cases" / case / "recordings" / f"pile_{i}.jpg"
            photographed.append(pile_profile(read_image(photo), pixel_size_m=px))
        print(f"{case} ({len(rendered)} piles): segment: mean photo - render | pile-to-pile sd")
        for seg in pile_segments(rendered, photographed):
            print(f"  {seg.name}: {np.mean(seg.rec - seg.sim):+.2e} | {np.std(seg.sim, ddof=1):.2e} {seg.unit}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
