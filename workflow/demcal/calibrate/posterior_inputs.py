"""What the workflow's posterior is made of (demcal.calibrate.posterior does the sampling): the
angle's response from the sequential search's emulator, the mat's bending strength as a second
response from runs at settings spread over the angle's posterior, and the choice of those settings.

Why the bending runs go where the angle's posterior is, and not over the whole box: the joint
posterior is the angle's times the strength's likelihood, so the strength only matters where the
angle already is on target; a handful of runs spread along that region (the ridge, typically)
teaches its emulator what it needs there, where the same runs spread over the box would mostly
land where the angle's likelihood is ~0. Spread = greedy maximin over the angle posterior's
resample in coded units (deterministic: it starts from the resample's point nearest its mean).
"""
from __future__ import annotations

import numpy as np

from demcal.calibrate.emulator import Emulator
from demcal.calibrate.multifidelity import CoKriging
from demcal.calibrate.posterior import Response
from demcal.calibrate.sequential import fit_emulator, history_arrays, to_coded
from demcal.errors import UserError


def angle_response(calibration: dict, measure: str, target: float, tolerance: float, history, cheap, bounds,
                   final_round: int) -> tuple[Response, dict]:
    """The measured angle against the emulator the search stopped on (co-kriging with a cheap
    fidelity), and the facts behind it for posterior.json."""
    settings = calibration["sequential"]
    seed = int(settings["seed"]) + int(final_round)
    if cheap:
        em = CoKriging(seed=seed).fit(*history_arrays(cheap, bounds), *history_arrays(history, bounds))
    else:
        em = fit_emulator(history, bounds, seed)
    sd = settings.get("target_sd_deg")
    source = "calibration.sequential.target_sd_deg" if sd else "calibration.tolerance_deg / 2"
    sd = float(sd) if sd else float(tolerance) / 2
    facts = {"response": measure, "measured": float(target), "measured_sd": sd, "measured_sd_source": source,
             "runs": len(history), "cheap_runs": len(cheap), "emulator_seed": seed, "emulator": type(em).__name__,
             "note": "from the search's runs only (one fresh seed each); the refine stage's runs share seeds "
                     "and are left out"}
    return Response(measure, em, float(target), sd, runs=None, unit="deg"), facts


def search_angle(inputs, params) -> tuple[list[str], np.ndarray, Response, dict]:
    """(factor names, bounds, the angle's response, its facts) from a posterior rule's inputs (the
    search's factors, decisions and final decision) and params (calibration, measure, target,
    tolerance): what both posterior scripts start from."""
    from demcal.calibrate.sequential_files import load_search
    names, bounds, final, _, history, cheap = load_search(inputs.factors, inputs.final, inputs.decisions,
                                                          params.measure)
    angle, facts = angle_response(params.calibration, params.measure, params.target, params.tolerance,
                                  history, cheap, bounds, final["round"])
    return names, bounds, angle, facts


def spread_settings(sample_coded: np.ndarray, k: int) -> np.ndarray:
    """k distinct points of a posterior resample, spread by greedy maximin (coded units)."""
    S = np.asarray(sample_coded, dtype=float)
    uniq = np.unique(np.round(S, 9), axis=0)
    if len(uniq) < k:
        raise UserError(f"calibration.posterior.bending.settings: {k} settings asked, the angle's posterior "
                        f"resample has {len(uniq)} distinct points: lower it")
    chosen = [int(np.argmin(np.sum((uniq - uniq.mean(axis=0)) ** 2, axis=1)))]
    dist = np.sum((uniq - uniq[chosen[0]]) ** 2, axis=1)
    while len(chosen) < k:
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.sum((uniq - uniq[nxt]) ** 2, axis=1))
    return uniq[chosen]


def bending_seeds(settings: dict, n_settings: int) -> list[list[int]]:
    """Run seeds per setting: seed_base + 1, + 2, ... in setting order (one fresh seed per run)."""
    base, m = int(settings["seed_base"]), int(settings["seeds"])
    return [[base + 1 + i * m + j for j in range(m)] for i in range(n_settings)]


def bending_response(settings_actual, strengths, bounds, measured: float, measured_sd: float,
                     seed: int) -> Response:
    """The measured strength against a GP of the simulated strength (Pa) over the runs; the seed
    noise is the runs' pooled within-setting variance (demcal.calibrate.emulator)."""
    X = to_coded(np.atleast_2d(np.asarray(settings_actual, dtype=float)), np.asarray(bounds, float))
    em = Emulator(seed=seed).fit(X, np.asarray(strengths, dtype=float))
    return Response("bending_strength_Pa", em, float(measured), float(measured_sd), runs=None, unit="Pa")
