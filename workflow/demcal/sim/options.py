"""Command-line options shared by the one-run CLIs (`demcal repose`, `demcal bending`): the same
config, profile, seed and factor levels select a run in both, whether the levels come from
`--set`, from a row of a design table (`--design FILE --run ID`, what the workflow's design runs
use) or from a levels file (`--levels optimum.json`, what its verification runs use)."""
from __future__ import annotations

import copy
import json
from pathlib import Path

from demcal.config import load_config, profile_settings, validate_config
from demcal.design.levels import run_level
from demcal.design.run_table import read_design, row_of
from demcal.errors import UserError


def add_run_selection(p) -> None:
    p.add_argument("--config", default=None, help="study config (default config/config.yaml)")
    p.add_argument("--profile", required=True, help="fidelity profile: tiny, quick, standard, paper")
    p.add_argument("--seed", type=int, default=None, help="packing seed (from the design row with --run)")
    p.add_argument("--set", action="append", default=[], metavar="FACTOR=VALUE",
                   help="a factor's level in actual units, e.g. --set X9=0.53 (repeatable)")
    p.add_argument("--design", default=None, help="design table (design.csv): take seed and levels of --run")
    p.add_argument("--run", default=None, help="run id of --design, e.g. 03")
    p.add_argument("--levels", default=None,
                   help="JSON file whose 'calibrated' mapping gives the levels (e.g. results/optimum/optimum.json)")
    p.add_argument("--profile-set", action="append", default=[], metavar="KEY=VALUE",
                   help="change one knob of the profile for this run, e.g. --profile-set dt_safety=0.15 "
                        "(convergence studies; repeatable)")
    p.add_argument("--out", required=True, help="output folder")


def parse_set_options(items) -> dict:
    out = {}
    for item in items or []:
        if "=" not in item:
            raise UserError(f"--set {item!r}: write FACTOR=VALUE, e.g. --set X9=0.53")
        k, v = item.split("=", 1)
        try:
            out[k.strip()] = float(v)
        except ValueError:
            raise UserError(f"--set {item!r}: {v!r} is not a number") from None
    return out


def levels_file(path) -> dict:
    """The levels of a JSON file's `calibrated` mapping (the optimum), as runs receive them."""
    try:
        data = json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise UserError(f"--levels {path}: file not found") from None
    except json.JSONDecodeError as exc:
        raise UserError(f"--levels {path}: not JSON ({exc})") from None
    if not isinstance(data.get("calibrated"), dict):
        raise UserError(f"--levels {path}: no 'calibrated' mapping of factor -> level")
    return {k: run_level(v) for k, v in data["calibrated"].items()}


def selected_run(args) -> tuple[int, dict]:
    """(seed, levels) of the run the options select; --set adds to or overrides the others."""
    if (args.design is None) != (args.run is None):
        raise UserError("--design and --run go together: --design results/pb/design.csv --run 03")
    if args.design is not None and args.levels is not None:
        raise UserError("give the levels once: --design/--run or --levels, not both")
    levels, seed = {}, args.seed
    if args.design is not None:
        row = row_of(read_design(args.design), args.run)
        if seed is not None and seed != row["seed"]:
            raise UserError(f"--seed {seed}: run {args.run} of {args.design} has seed {row['seed']}")
        seed, levels = row["seed"], row["levels"]
    elif args.levels is not None:
        levels = levels_file(args.levels)
    if seed is None:
        raise UserError("--seed is required (or --design FILE --run ID, whose row has the seed)")
    return int(seed), {**levels, **parse_set_options(args.set)}


def simulate_selected(args, command: str, simulate, **options):
    """Run `simulate(cfg, profile, seed, levels, out, **options)` for the run the options select;
    None, after a message naming the log, when the simulation failed."""
    from demcal.sim.yade_runner import SimulationError

    cfg = run_config(args)
    seed, levels = selected_run(args)
    try:
        return simulate(cfg, args.profile, seed, levels, Path(args.out), **options)
    except SimulationError as exc:
        print(f"demcal {command}: simulation failed: {exc}")
        return None


def run_config(args) -> dict:
    """The validated study config with this run's `--profile-set` overrides applied."""
    return with_profile_overrides(load_config(args.config), args.profile, args.profile_set)


def with_profile_overrides(cfg: dict, profile: str, items) -> dict:
    """A copy of cfg whose profile `profile` has the `--profile-set KEY=VALUE` items applied.

    Only keys the profile already has may change (a typo must not pass as a new knob), and the
    result is validated again, so a value out of range is refused before any simulation.
    """
    if not items:
        return cfg
    prof = profile_settings(cfg, profile)
    for item in items:
        if "=" not in item:
            raise UserError(f"--profile-set {item!r}: write KEY=VALUE, e.g. --profile-set dt_safety=0.15")
        key, value = (t.strip() for t in item.split("=", 1))
        if key not in prof:
            raise UserError(f"--profile-set {item!r}: profile {profile!r} has no key {key!r}; "
                            f"its keys are {sorted(prof)}")
        try:
            prof[key] = float(value)
        except ValueError:
            raise UserError(f"--profile-set {item!r}: {value!r} is not a number") from None
    out = copy.deepcopy(cfg)
    out["profiles"][profile] = prof
    return validate_config(out, source=f"profile {profile!r} with --profile-set")
