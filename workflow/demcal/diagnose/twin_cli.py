"""`demcal twin`: a recordings folder from YADE with a hidden mechanism at strength S, concealed
from the headline numbers (docs/diagnosis.md, "Concealed-effect twins").

    demcal twin --config FILE --profile NAME --mechanism NAME|none --strength S --seed N \\
                --levels FILE --out DIR --truth FILE [--piles 5] [--mats 3] [--no-bending] [--no-conceal]

DIR holds what a lab would hand over (recordings.yaml, photos, curves); the truth goes only to
--truth, the runs and the overlay config to --work (default: next to the truth file).
Every input is checked before any simulation runs.
"""
from __future__ import annotations

import sys
from pathlib import Path

from demcal.diagnose.twin_setting import NAMES


def add_arguments(p):
    p.add_argument("--config", default=None, help="study config the twin extends (default config/config.yaml)")
    p.add_argument("--profile", required=True, help="fidelity profile of the simulations, e.g. tiny")
    p.add_argument("--mechanism", required=True, help=f"hidden mechanism: {', '.join(NAMES)}")
    p.add_argument("--strength", type=float, default=None,
                   help="S in [0, 1]: 0 = off, 1 = the top of the documented range (default 0 with none)")
    p.add_argument("--seed", type=int, required=True, help="twin seed N: picks the seed block 20000 + 100 N")
    p.add_argument("--levels", default=None, help="calibrated baseline levels (JSON with a 'calibrated' mapping)")
    p.add_argument("--out", required=True, help="recordings folder to write")
    p.add_argument("--truth", required=True, help="JSON file for the truth (outside --out)")
    p.add_argument("--work", default=None, help="runs and overlay config (default: TRUTH's folder/<stem>_work)")
    p.add_argument("--piles", type=int, default=5, help="replicate piles photographed (default 5; 0: mats only)")
    p.add_argument("--mats", type=int, default=3, help="replicate mats pressed and broken (default 3)")
    p.add_argument("--no-bending", action="store_true", help="piles only: no mat runs, no bending concealment")
    p.add_argument("--no-conceal", action="store_true", help="no re-tuning of the baseline parameters")
    p.add_argument("--conceal-seeds", type=int, default=2, help="paired seeds per concealment step (default 2)")
    p.add_argument("--max-steps", type=int, default=4, help="re-tuned values tried per headline at most (default 4)")
    p.add_argument("--mm-per-px", type=float, default=0.25, help="photo scale (default 0.25 mm/px)")
    p.add_argument("--lab-dt", type=float, default=0.1, help="logger interval in lab seconds (default 0.1: 10 Hz)")
    p.add_argument("--camera", choices=("lab", "ideal"), default="lab",
                   help="lab: tilt 1-2 deg, uneven light, JPEG (default); ideal: the rendered picture as PNG")
    p.add_argument("--displacement-offset", type=float, default=0.0,
                   help="crosshead zero error added to every logged displacement, m (default 0)")
    p.add_argument("--jobs", type=int, default=1, help="simulations at a time (default 1; 2 on a 2-core machine)")
    p.add_argument("--load-noise", type=float, default=0.005, help="load-cell noise, share of the peak (default 0.005)")


def options(args):
    from demcal.diagnose.twin import TwinOptions
    from demcal.errors import UserError
    strength = args.strength
    if strength is None:
        if args.mechanism != "none":
            raise UserError("--strength is required with a mechanism: S in [0, 1]")
        strength = 0.0
    return TwinOptions(config=Path(args.config) if args.config else None, profile=args.profile,
                       mechanism=args.mechanism, strength=strength, seed=args.seed, out=Path(args.out),
                       truth=Path(args.truth), levels=Path(args.levels) if args.levels else None,
                       piles=args.piles, mats=args.mats, bending=not args.no_bending, conceal=not args.no_conceal,
                       conceal_seeds=args.conceal_seeds, max_steps=args.max_steps, mm_per_px=args.mm_per_px,
                       lab_dt_s=args.lab_dt, load_noise=args.load_noise,
                       work=Path(args.work) if args.work else None, jobs=args.jobs,
                       camera=args.camera, displacement_offset_m=args.displacement_offset)


def log(msg: str) -> None:
    sys.stderr.write(f"demcal twin: {msg}\n")  # one write: runs log from 2 threads
    sys.stderr.flush()


def run(args) -> int:
    from demcal.diagnose.twin import make_twin
    truth = make_twin(options(args), log=log)
    rec = truth["recorded"]
    print(f"recordings {truth['recordings']['folder']}: {'; '.join(truth['recordings']['what'])}")
    parts = ([f"angle repeats mean {rec['angle_deg']['mean']:.2f} deg (n {rec['angle_deg']['n']})"] if "angle_deg" in rec
             else []) + ([f"strength mean {rec['strength_Pa']['mean']:.0f} Pa"] if "strength_Pa" in rec else [])
    print(", ".join(parts) + f"; truth in {args.truth}, {truth['wall_time_s']:.0f} s")
    return 0
