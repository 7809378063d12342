"""A recordings folder made from simulated repose runs: each pile rendered as a front-view photo at
a known scale, their angles as the measured repeats. It stands in for a laboratory whose material
has an effect the calibrated model lacks (run with a mechanism switched on), so that
`demcal locate` can be shown to find it.

    python -m demcal.diagnose.photograph RUN_DIR ... --out DIR --mm-per-px 0.25 [--source TEXT]

Writes DIR/pile_<seed>.png and DIR/recordings.yaml (pile.photos with mm_per_px and floor_row,
pile.angle_deg.repeats). The photo is the same render the diagnosis measures simulated piles
with, so the pile test compares like with like; the simulated side may still be rendered at
another scale (locate renders at the photos' scale).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

from demcal.diagnose.simulated import load_repose_run, pile_photo, run_kind
from demcal.errors import UserError
from demcal.imaging.pile_image import write_png
from demcal.imaging.render import front_view_floor_row
from demcal.measure.particles import load_particles
from demcal.recordings.load import FILE_NAME


def rendered_pile(run_folder: Path, mm_per_px: float):
    """(ReposeRun, front-view render at mm_per_px) of a repose run; refuses a pile the photo code
    cannot measure. Also the twin's camera starts from this render (demcal.diagnose.twin)."""
    if run_kind(Path(run_folder)) != "repose":
        raise UserError(f"{run_folder}: not a repose run (a pile photo needs yade/particles.csv)")
    px = mm_per_px * 1e-3
    run = load_repose_run(Path(run_folder), pixel_size_m=px)
    return run, pile_photo(load_particles(Path(run_folder) / "yade" / "particles.csv"), px)


def photograph(runs: list[Path], out: Path, *, mm_per_px: float, source: str = "") -> Path:
    if len(runs) < 1:
        raise UserError("no repose run folder given")
    for r in runs:  # every folder checked before any photo is written
        if run_kind(Path(r)) != "repose":
            raise UserError(f"{r}: not a repose run (a pile photo needs yade/particles.csv)")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    photos, angles = [], []
    for r in runs:
        run, img = rendered_pile(Path(r), mm_per_px)
        name = f"pile_{run.seed}.png"
        write_png(out / name, img)
        photos.append({"file": name, "mm_per_px": mm_per_px, "floor_row": front_view_floor_row(img)})
        angles.append(round(run.angle_deg, 4))
    doc = {"source": source or "simulated repose runs: " + ", ".join(str(r) for r in runs),
           "notes": "front-view renders of simulated piles, azimuth 0 (demcal.diagnose.photograph); the angle "
                    "repeats are each run's geometric angle (result.json angle_deg), the angle the calibration targets",
           "pile": {"photos": photos, "angle_deg": {"repeats": angles}}}
    path = out / FILE_NAME
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m demcal.diagnose.photograph", description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="repose run folders (demcal repose --out)")
    p.add_argument("--out", required=True, help="recordings folder to write")
    p.add_argument("--mm-per-px", type=float, default=0.25, help="photo scale, mm per pixel (default 0.25)")
    p.add_argument("--source", default="", help="what these recordings are (recordings.yaml 'source')")
    args = p.parse_args(argv)
    try:
        print(photograph([Path(r) for r in args.runs], Path(args.out), mm_per_px=args.mm_per_px, source=args.source))
    except UserError as exc:
        print(f"photograph: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
