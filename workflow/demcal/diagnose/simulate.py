"""The simulated side of a diagnosis when none is given: N seeds of each test the recordings need,
at the calibrated levels, in a cache folder (CACHE/repose/seed_S, CACHE/bending/seed_S).

Seeds are BASE_SEED, BASE_SEED + 1, ...: fixed, so a rerun gives the same numbers, and apart from
the calibration's own seeds (1, 2, ...), so the diagnosis is not judged on the runs it was fitted to.
A folder whose result.json was written with exactly the parameters this run would get is reused;
one written with other parameters is refused (deleting someone's runs is not ours to do).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from demcal.errors import UserError

BASE_SEED = 101


def seeds(n: int, base: int = BASE_SEED) -> list[int]:
    return [base + i for i in range(n)]


def _params(kind: str, cfg: dict, profile: str, seed: int, levels: dict) -> dict:
    if kind == "repose":
        from demcal.sim.repose_params import repose_params
        return repose_params(cfg, profile, seed, levels)
    from demcal.sim.bending_params import bending_params
    return bending_params(cfg, profile, seed, levels)


def _simulate(kind: str):
    if kind == "repose":
        from demcal.sim.repose_cli import run_repose
        return run_repose
    from demcal.sim.bending_cli import run_bending
    return run_bending


def cached(folder: Path, params: dict) -> bool:
    """True when folder holds a finished run with these parameters; UserError when it holds another."""
    path = folder / "result.json"
    if not path.is_file():
        return False
    try:
        had = json.loads(path.read_text()).get("parameters")
    except json.JSONDecodeError:
        return False  # a torn write: simulate again
    if had != json.loads(json.dumps(params)):
        raise UserError(f"{folder}: holds a run with other parameters (config, profile, levels or seed); "
                        "give another --runs-cache or remove that folder")
    return True


def plan(kinds, cfg: dict, profile: str, seed_list: list[int], levels: dict, cache: Path):
    """[(kind, seed, folder, params, cached)] for every run; checks every cache folder first, so a
    refusal comes before any simulation."""
    out = []
    for kind in sorted(kinds, key=("repose", "bending").index):
        for s in seed_list:
            folder = Path(cache) / kind / f"seed_{s}"
            params = _params(kind, cfg, profile, s, levels)
            out.append((kind, s, folder, params, cached(folder, params)))
    return out


def ensure_runs(runs_plan, cfg: dict, profile: str, levels: dict, *, log=print,
                simulate=None) -> dict[str, list[Path]]:
    """Simulate what the plan lacks, one run at a time; {kind: [folder per seed]}.
    simulate(kind) -> run function: the YADE runs by default (a test may give a fake)."""
    from demcal.sim.yade_runner import SimulationError
    todo = sum(not c for *_, c in runs_plan)
    out: dict[str, list[Path]] = {}
    for kind, s, folder, _, is_cached in runs_plan:
        out.setdefault(kind, []).append(folder)
        if is_cached:
            log(f"{kind} seed {s}: cached in {folder}")
            continue
        log(f"{kind} seed {s}: simulating ({todo} run(s) left, this one included)")
        try:
            (simulate or _simulate)(kind)(cfg, profile, s, levels, folder)
        except SimulationError as exc:
            raise UserError(f"{kind} seed {s} failed ({exc}); its log is in {folder / 'yade'}") from None
        todo -= 1
    return out


def stderr_log(msg: str) -> None:
    print(f"demcal locate: {msg}", file=sys.stderr, flush=True)
