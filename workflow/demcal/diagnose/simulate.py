"""The simulated side of a diagnosis when none is given: N seeds of each test the recordings need,
at the calibrated levels, in a cache folder (CACHE/repose/seed_S, CACHE/bending/seed_S).

Seeds are BASE_SEED, BASE_SEED + 1, ...: fixed, so a rerun gives the same numbers, and apart from
the calibration's own seeds (1, 2, ...), so the diagnosis is not judged on the runs it was fitted to.
A folder whose result.json was written with exactly the parameters this run would get, by the same
simulation code on the same math path (demcal.sim.yade_runner.code_identity), is reused; one written
with other parameters or other code is refused (deleting someone's runs is not ours to do).
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from demcal.errors import UserError
from demcal.sim.yade_runner import code_identity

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
        result = json.loads(path.read_text())
    except json.JSONDecodeError:
        return False  # a torn write: simulate again
    if result.get("parameters") != json.loads(json.dumps(params)):
        raise UserError(f"{folder}: holds a run with other parameters (config, profile, levels or seed); "
                        "give another cache folder or remove that one")
    had, now = (result.get("simulation") or {}).get("code"), code_identity()
    if had != now:
        raise UserError(f"{folder}: holds a run made by other simulation code or math path ({had or 'not recorded'}; "
                        f"now {now}); the same seed may give another packing: remove that folder (or the "
                        "whole cache) to simulate it again, or give another cache folder")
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
                simulate=None, jobs: int = 1) -> dict[str, list[Path]]:
    """Simulate what the plan lacks; {kind: [folder per seed]}. simulate(kind) -> run function:
    the YADE runs by default (a test may give a fake). jobs: runs at a time (ensure_batches)."""
    return ensure_batches([(runs_plan, cfg, levels)], profile, log=log, simulate=simulate, jobs=jobs)[0]


def ensure_batches(batches, profile: str, *, log=print, simulate=None, jobs: int = 1) -> list[dict[str, list[Path]]]:
    """Several plans, each with its own config and levels [(plan, cfg, levels)], run together
    `jobs` at a time (each YADE run is its own one-thread process: 2 jobs fill a 2-core machine);
    one {kind: [folder per seed]} per batch. A failed run fails the call once the runs already
    started have ended; those, and every finished run, are kept."""
    from concurrent.futures import ThreadPoolExecutor
    from demcal.sim.yade_runner import SimulationError
    outs, todo = [], []
    for runs_plan, cfg, levels in batches:
        out: dict[str, list[Path]] = {}
        for kind, s, folder, _, is_cached in runs_plan:
            out.setdefault(kind, []).append(folder)
            if is_cached:
                log(f"{kind} seed {s}: cached in {folder}")
            else:
                todo.append((kind, s, folder, cfg, levels))
        outs.append(out)
    left = [len(todo)]

    def one(item):
        kind, s, folder, cfg, levels = item
        log(f"{kind} seed {s}: simulating in {folder} ({left[0]} run(s) of this batch not yet done)")
        try:
            (simulate or _simulate)(kind)(cfg, profile, s, levels, folder)
        except SimulationError as exc:
            return f"{kind} seed {s} failed ({exc}); its log is in {folder / 'yade'}"
        left[0] -= 1
        return None

    errors: list = []
    if jobs <= 1 or len(todo) <= 1:
        for item in todo:
            errors.append(one(item))
            if errors[-1]:
                break
    else:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            errors = list(pool.map(one, todo))
    failed = [e for e in errors if e]
    if failed:
        raise UserError(failed[0] + (f" (and {len(failed) - 1} more)" if len(failed) > 1 else ""))
    return outs


def stderr_log(msg: str) -> None:
    sys.stderr.write(f"demcal locate: {msg}\n")  # one write: runs log from 2 threads
    sys.stderr.flush()
