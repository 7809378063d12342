"""`demcal cache pack|unpack`: a diagnosis run cache as a small committed archive (run_archive).

    demcal cache pack --cache DIR --out ARCHIVES [--code-commit C] [--note TEXT]
    demcal cache unpack ARCHIVES --cache DIR
    demcal cache stamp --cache DIR --code-commit C      # runs made before runs named their code
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from demcal.errors import UserError


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="action", required=True)
    a = sub.add_parser("pack", help="archive the runs of a cache folder (what a diagnosis reads back)")
    a.add_argument("--cache", required=True, help="the cache folder (e.g. results/benchmarks/diagnosis_twins/cache)")
    a.add_argument("--out", required=True, help="folder to write (one tar.xz per setting and manifest.json)")
    a.add_argument("--code-commit", default=None,
                   help="git commit the runs without a recorded yade_scripts fingerprint were made from (stamped)")
    a.add_argument("--note", default="", help="a line kept in the archive's manifest (what made these runs)")
    b = sub.add_parser("unpack", help="add the archived runs to a cache folder (nothing overwritten)")
    b.add_argument("archives", help="folder written by `demcal cache pack`")
    b.add_argument("--cache", required=True)
    c = sub.add_parser("stamp", help="write the code identity into runs that lack it, in place")
    c.add_argument("--cache", required=True, help="folder searched for run folders (any depth)")
    c.add_argument("--code-commit", required=True, help="git commit those runs were made from, on this machine")


def run(args) -> int:
    from demcal.diagnose import run_archive
    if args.action == "pack":
        if not Path(args.cache).is_dir():
            raise UserError(f"--cache {args.cache}: no such folder")
        manifest = run_archive.pack(Path(args.cache), Path(args.out), code_commit=args.code_commit, note=args.note)
        print(json.dumps(manifest, indent=1))
        if manifest["left_out_unrecorded_code"]:
            print(f"demcal cache: {len(manifest['left_out_unrecorded_code'])} run(s) left out: their result.json does "
                  "not name the simulation code (give --code-commit if you know it)", file=sys.stderr)
        return 0
    if args.action == "stamp":
        if not Path(args.cache).is_dir():
            raise UserError(f"--cache {args.cache}: no such folder")
        n = run_archive.stamp(Path(args.cache), args.code_commit)
        print(f"demcal cache: {n} run(s) in {args.cache} stamped as made from {args.code_commit}", file=sys.stderr)
        return 0
    run_archive.unpack(Path(args.archives), Path(args.cache), log=lambda m: print(f"demcal cache: {m}", file=sys.stderr))
    return 0
