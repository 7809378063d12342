"""`demcal` command line: one sub-command per job, each a module with `add_arguments` and `run`.

Sub-command modules are imported only when chosen, so `demcal reanalyze` never pays for the
simulation code and vice versa.
"""
from __future__ import annotations

import argparse
import importlib
import sys

from demcal.errors import UserError

# name -> (module, one-line help)
SUBCOMMANDS = {
    "reanalyze": ("demcal.stats.reanalyze_cli", "analyse PB / BBD runs you already have (no simulation)"),
    "repose": ("demcal.sim.repose_cli", "one cylinder-lifting angle-of-repose run in YADE"),
    "bending": ("demcal.sim.bending_cli", "compress a substrate mat and break it in 3-point bending"),
    "locate": ("demcal.diagnose.locate_cli", "compare simulated runs with recordings: where the misfit exceeds noise"),
    "signatures": ("demcal.diagnose.signatures_cli", "measure what each candidate mechanism moves, against the seed noise"),
    "diagnose": ("demcal.diagnose.diagnose_cli", "locate a mismatch, name the physics left out, refit it and re-simulate"),
    "twin": ("demcal.diagnose.twin_cli", "recordings from YADE with a hidden, concealed mechanism (truth kept apart)"),
    "cache": ("demcal.diagnose.cache_cli", "pack a diagnosis run cache into a small archive, or unpack one into a cache"),
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="demcal", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    chosen = (argv if argv is not None else sys.argv[1:])[:1]
    for name, (module, help_text) in SUBCOMMANDS.items():
        p = sub.add_parser(name, help=help_text)
        if chosen and chosen[0] == name:
            importlib.import_module(module).add_arguments(p)
    args = parser.parse_args(argv)
    module = importlib.import_module(SUBCOMMANDS[args.command][0])
    try:
        return int(module.run(args) or 0)
    except UserError as exc:
        print(f"demcal {args.command}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
