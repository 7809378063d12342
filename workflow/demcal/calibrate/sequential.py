"""Sequential calibration: which settings to simulate next, and when the emulator's best setting is
ready for the refine stage's verification (docs/calibration.md, "Sequential calibration").

Pure functions of the runs so far (the history), deterministic given a seed:

* **start**: with no history, a scrambled Sobol design of `start_settings` points in the box, each to
  be run with `start_seeds` seeds; the replicates give the seed noise the emulator needs.
* **acquisition**: the probability that the *mean* response at x lies in target +- tolerance under
  the emulator, `hit` (default), or the expected improvement on |mean - target| over the best
  setting so far, `ei`; maximised over a seeded Sobol candidate set plus the settings already run
  (so a replicate is possible: two picks of one setting mean two seeds there).
* **batch** of k settings per round (the `-j` of the caller): kriging believer, i.e. after each pick
  the emulator is told a pretend run at the pick equal to its own prediction (kernel kept), which
  shrinks its sd there; the next pick is the acquisition's maximum on that.
* **stop**: the predicted hit set is the setting with the highest hit probability; when that
  probability is >= `threshold` the point goes to the refine stage (`handover`), whose criterion
  (the 95 % interval of its own mean inside target +- tolerance) decides `calibrated`.

Settings are passed in actual units with the factor bounds; the emulator works in coded units.
A `Round` is the JSON record one Snakemake checkpoint round would read and write.
"""
from __future__ import annotations

import json
import math
import numbers
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats
from scipy.stats import qmc

from demcal.calibrate.emulator import Emulator
from demcal.errors import UserError

ACQUISITIONS = ("hit", "ei")
CANDIDATES = 1024                 # Sobol candidates per round (a power of 2 keeps the set balanced)


# ----------------------------------------------------------------------------- input checks


def check_bounds(bounds) -> np.ndarray:
    b = np.asarray(bounds, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] < 1:
        raise UserError(f"bounds: expected one (low, high) pair per factor, got shape {b.shape}")
    if not np.all(np.isfinite(b)):
        raise UserError("bounds: a bound is not finite")
    bad = np.flatnonzero(b[:, 1] <= b[:, 0])
    if bad.size:
        i = int(bad[0])
        raise UserError(f"bounds: factor {i} has low {b[i, 0]:g} >= high {b[i, 1]:g} (inverted or empty)")
    return b


def _is_number(v) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def check_problem(target, tolerance, batch) -> None:
    if not _is_number(target):
        raise UserError(f"target: must be a finite number, got {target!r}")
    if not (_is_number(tolerance) and tolerance > 0):
        raise UserError(f"tolerance: must be > 0, got {tolerance!r}")
    if not (isinstance(batch, (int, np.integer)) and batch >= 1):
        raise UserError(f"batch: must be an integer >= 1, got {batch!r}")


def to_coded(x, bounds: np.ndarray) -> np.ndarray:
    lo, hi = bounds[:, 0], bounds[:, 1]
    return 2.0 * (np.asarray(x, dtype=float) - lo) / (hi - lo) - 1.0


def to_actual(c, bounds: np.ndarray) -> np.ndarray:
    lo, hi = bounds[:, 0], bounds[:, 1]
    return lo + (np.asarray(c, dtype=float) + 1.0) * (hi - lo) / 2.0


def history_arrays(history, bounds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Runs as (coded settings, responses). A run is a mapping with `setting` (actual units) and
    `value`, or a (setting, value) pair."""
    xs, ys = [], []
    for i, run in enumerate(history):
        setting, value = (run["setting"], run["value"]) if isinstance(run, dict) else run
        setting = np.asarray(setting, dtype=float).ravel()
        if setting.size != bounds.shape[0]:
            raise UserError(f"history[{i}].setting: {setting.size} levels for {bounds.shape[0]} factors")
        if not _is_number(value):
            raise UserError(f"history[{i}].value: response is {value!r} (leave a failed run out, do not pass NaN)")
        if np.any((setting < bounds[:, 0] - 1e-9) | (setting > bounds[:, 1] + 1e-9)):
            raise UserError(f"history[{i}].setting: {setting.tolist()} lies outside the bounds")
        xs.append(to_coded(setting, bounds))
        ys.append(float(value))
    d = bounds.shape[0]
    return np.array(xs).reshape(-1, d), np.array(ys)


# ----------------------------------------------------------------------------- acquisition


def hit_probability(mean, sd, target: float, tolerance: float) -> np.ndarray:
    """P(target - tolerance <= mean response <= target + tolerance) with the mean ~ N(mean, sd^2)."""
    sd = np.maximum(sd, 1e-12)
    return stats.norm.cdf((target + tolerance - mean) / sd) - stats.norm.cdf((target - tolerance - mean) / sd)


def expected_distance_improvement(mean, sd, target: float, best_distance: float) -> np.ndarray:
    """E[max(0, best_distance - |f - target|)] with f ~ N(mean, sd^2), in closed form: the triangle
    (d* - |z - T|) integrated against the normal density on [T - d*, T + d*]."""
    sd = np.maximum(sd, 1e-12)
    a, b, c = target - best_distance, target, target + best_distance
    za, zb, zc = (a - mean) / sd, (b - mean) / sd, (c - mean) / sd
    Phi, phi = stats.norm.cdf, stats.norm.pdf
    rising = (mean - a) * (Phi(zb) - Phi(za)) - sd * (phi(zb) - phi(za))
    falling = (c - mean) * (Phi(zc) - Phi(zb)) + sd * (phi(zc) - phi(zb))
    return np.maximum(rising + falling, 0.0)


def candidates(d: int, seed: int, extra: np.ndarray | None = None) -> np.ndarray:
    pts = 2.0 * qmc.Sobol(d, scramble=True, seed=seed).random(CANDIDATES) - 1.0
    return pts if extra is None or not len(extra) else np.vstack([extra, pts])


def start_design(d: int, n_settings: int, seed: int) -> np.ndarray:
    """Scrambled Sobol points in [-1, 1]^d (n a power of 2 keeps their balance)."""
    return 2.0 * qmc.Sobol(d, scramble=True, seed=seed).random(n_settings) - 1.0


def default_start_settings(d: int) -> int:
    """At least 2 d settings, rounded up to a power of 2 (4 for 2 factors, 8 for 3 or 4)."""
    return 1 << max(2, math.ceil(math.log2(2 * d)))


# ----------------------------------------------------------------------------- the rule


@dataclass
class Assessment:
    best_setting: list[float]        # actual units: the predicted hit set (highest hit probability)
    best_coded: list[float]
    hit_probability: float
    predicted_mean: float
    predicted_sd: float              # sd of the mean response there
    noise_sd: float                  # pooled seed-to-seed sd
    noise_df: int
    runs: int
    stop: bool                       # hit_probability >= threshold: hand over to verification


def fit_emulator(history, bounds, seed: int = 0, noise_variance: float | None = None) -> Emulator:
    b = check_bounds(bounds)
    X, y = history_arrays(history, b)
    if not len(y):
        raise UserError("history: no runs yet")
    return Emulator(seed=seed, noise_variance=noise_variance).fit(X, y)


def assess(history, bounds, target: float, tolerance: float, threshold: float = 0.9, seed: int = 0,
           emulator: Emulator | None = None) -> Assessment:
    """Where the emulator expects a hit, how sure it is, and whether that is enough to verify."""
    check_problem(target, tolerance, 1)
    if not 0 < threshold < 1:
        raise UserError(f"threshold: must lie in (0, 1), got {threshold!r}")
    b = check_bounds(bounds)
    em = emulator or fit_emulator(history, b, seed)
    cand = candidates(b.shape[0], seed + 1, em.replicates.settings)
    mean, sd, _ = em.predict(cand)
    p = hit_probability(mean, sd, target, tolerance)
    i = int(np.argmax(p))
    return Assessment(to_actual(cand[i], b).tolist(), cand[i].tolist(), float(p[i]), float(mean[i]), float(sd[i]),
                      em.noise_sd, em.replicates.noise_df, int(em.replicates.counts.sum()), bool(p[i] >= threshold))


def propose(history, bounds, target: float, tolerance: float, batch: int, seed: int,
            acquisition: str = "hit", start_settings: int | None = None, start_seeds: int = 2,
            emulator: Emulator | None = None, min_spacing: float = 0.0) -> list[list[float]]:
    """The settings (actual units) to simulate next, one seed each; with no history, the start
    design with every setting listed `start_seeds` times. A setting listed twice gets two seeds.
    min_spacing > 0 (coded units) keeps the picks of one batch that far apart (a local penalty on
    top of the kriging believer, which at a large seed noise mostly picks one setting twice)."""
    check_problem(target, tolerance, batch)
    b = check_bounds(bounds)
    if acquisition not in ACQUISITIONS:
        raise UserError(f"acquisition: one of {ACQUISITIONS}, got {acquisition!r}")
    d = b.shape[0]
    if not len(history):
        n = start_settings or default_start_settings(d)
        if n < 2 or start_seeds < 2:
            raise UserError("start_settings and start_seeds: at least 2 each (the seed noise needs replicates)")
        pts = start_design(d, n, seed)
        return [to_actual(p, b).tolist() for p in pts for _ in range(start_seeds)]
    em = emulator or fit_emulator(history, b, seed)
    cand = candidates(d, seed + 1 + len(history), em.replicates.settings)
    picks: list[np.ndarray] = []
    believed = em
    best_distance = _best_distance(em, target)
    for _ in range(batch):
        mean, sd, _ = believed.predict(cand)
        score = (hit_probability(mean, sd, target, tolerance) if acquisition == "hit"
                 else expected_distance_improvement(mean, sd, target, best_distance))
        for p in picks:
            score = np.where(np.linalg.norm(cand - p, axis=1) < min_spacing, -np.inf, score)
        i = int(np.argmax(score))
        picks.append(cand[i])
        # kriging believer: pretend the pick was run and came out as predicted (kernel kept)
        believed = believed.with_believed(cand[i][None, :], mean[i:i + 1])
    return [to_actual(p, b).tolist() for p in picks]


def _best_distance(em: Emulator, target: float) -> float:
    """Smallest predicted |mean - target| among the settings already run (noisy-EI plug-in)."""
    mean, _, _ = em.predict(em.replicates.settings)
    return float(np.min(np.abs(mean - target)))


def handover(emulator: Emulator, coded_point) -> dict:
    """What the refine stage's RefinementRule needs in place of the response-surface optimum: a
    start, the direction in which the emulator's mean rises fastest there, and its slope."""
    g = emulator.gradient(coded_point)
    norm = float(np.linalg.norm(g))
    flat = FLAT * emulator.noise_sd
    if not norm > flat:
        # A few settings fitted with a length scale at its lower bound: the mean is a bump on each
        # setting and flat at its centre (seen at CI size: 2 settings x 2 seeds, the hit point one of
        # them). The line then follows the runs: the slope of a plane through the emulator's means
        # at the settings run (least squares weighted by their runs; minimum norm where the settings
        # span fewer dimensions than the factors), the direction in which the response rises there.
        rep = emulator.replicates
        g = design_slope(rep.settings, emulator.predict(rep.settings)[0], rep.counts)
        norm = float(np.linalg.norm(g))
    if not norm > flat:
        raise UserError("handover: the emulator's mean is flat at the hit point and across the settings run; "
                        "no refinement line (widen the factor ranges or run more settings)")
    return {"start": list(map(float, coded_point)), "direction": (g / norm).tolist(), "model_slope": norm}


FLAT = 1e-8  # a gradient below this many seed-noise sds per coded unit is no direction


def design_slope(settings, means, counts) -> np.ndarray:
    """d(response)/d(coded factor) of the weighted least-squares plane through the setting means."""
    w = np.asarray(counts, float)
    # centred on the weighted mean setting, so the minimum-norm slope lies in the span of the settings
    X = settings - np.average(settings, axis=0, weights=w)
    y = means - np.average(means, weights=w)
    coef, *_ = np.linalg.lstsq(X * np.sqrt(w)[:, None], y * np.sqrt(w), rcond=None)
    return coef


# ----------------------------------------------------------------------------- the round record


@dataclass
class Round:
    """One round of a sequential calibration: what was proposed and (once run) what came back.
    `runs` holds {"setting": [...actual...], "seed": int, "value": float} per finished run."""
    index: int
    target: float
    tolerance: float
    bounds: list[list[float]]
    seed: int
    proposed: list[list[float]]
    seeds: list[int] = field(default_factory=list)
    runs: list[dict] = field(default_factory=list)
    assessment: dict | None = None   # the stop rule on the history up to and including this round

    def to_json(self, path=None) -> str:
        text = json.dumps(asdict(self), indent=2)
        if path is not None:
            Path(path).write_text(text + "\n")
        return text

    @classmethod
    def from_json(cls, source) -> "Round":
        text = Path(source).read_text() if isinstance(source, Path) or (
            isinstance(source, str) and not source.lstrip().startswith("{")) else source
        raw = json.loads(text)
        return cls(**raw)


def history_of(rounds: list[Round]) -> list[dict]:
    """All finished runs of the rounds, in order: the history `propose` and `assess` read."""
    return [run for r in rounds for run in r.runs]


def fresh_seeds(seed_base: int, runs_so_far: int, n: int) -> list[int]:
    """Seeds for the next n runs: every run gets one of its own (seed_base + 1, + 2, ... over all
    runs of the search, both fidelities), so the seed noise is independent between runs, as the
    emulator assumes."""
    return [seed_base + runs_so_far + i + 1 for i in range(n)]


@dataclass
class Settings:
    """The knobs of a sequential calibration (config `calibration.sequential`, docs/calibration.md)."""
    batch: int = 2
    seed: int = 0                     # the designs' and the emulator's seed: round k uses seed + k
    max_runs: int = 60
    threshold: float = 0.9
    acquisition: str = "hit"
    start_settings: int | None = None
    start_seeds: int = 2
    seed_base: int = 0                # run seeds are seed_base + 1, + 2, ... (one per run)
    min_spacing: float = 0.0


@dataclass
class Fidelities:
    """A cheap fidelity beside the study's own (config `calibration.fidelities`): the cheap runs map
    the landscape once, in the start; every later round runs the expensive fidelity only."""
    cheap_settings: int               # Sobol settings of the cheap start (the expensive start is its first points)
    cheap_seeds: int = 2


def decide(history, index: int, bounds, target: float, tolerance: float, settings: Settings,
           cheap_history=None, fidelities: Fidelities | None = None) -> dict:
    """Decision `index` of a sequential calibration from the finished runs of the rounds before it:
    what one Snakemake checkpoint round writes. `action` is

    * "simulate": run `settings` (actual units) with `seeds` (one fresh seed per run), then decide again;
    * "handover": the stop rule fired (`reason` "threshold") or the next round would pass
      `max_runs` (`reason` "max_runs"): the emulator's best setting goes to the refine stage, whose
      verification decides `calibrated`; `assessment` and `line` say where and along which direction.

    Round k's emulator and proposal use seed + k, so the decisions are a pure function of the
    history and the settings: a resumed calibration takes the same decisions.

    With `fidelities` (two-level search, docs/calibration.md "Multi-fidelity"): `history` holds the
    expensive runs, `cheap_history` the cheap ones; round 0 lists both starts (`fidelity` per run),
    the emulator is the co-kriging of both levels, and every later round proposes expensive runs.
    `max_runs` counts the expensive runs."""
    if fidelities is not None:
        return _decide_two_levels(history, cheap_history or [], index, bounds, target, tolerance, settings, fidelities)
    s = settings
    b = check_bounds(bounds)
    out = {"round": int(index), "runs_so_far": len(history), "target": float(target), "tolerance": float(tolerance)}
    em = assessment = None
    if index > 0:
        em = fit_emulator(history, b, s.seed + index)
        assessment = assess(history, b, target, tolerance, s.threshold, s.seed + index, em)
        out["assessment"] = asdict(assessment)
        if assessment.stop:
            return {**out, "action": "handover", "reason": "threshold", **_line(em, assessment)}
    proposed = propose(history, b, target, tolerance, s.batch, s.seed + index, s.acquisition,
                       s.start_settings, s.start_seeds, emulator=em, min_spacing=s.min_spacing)
    if len(history) + len(proposed) > s.max_runs:
        if assessment is None:
            raise UserError(f"max_runs: {s.max_runs} is smaller than the start design's {len(proposed)} runs")
        return {**out, "action": "handover", "reason": "max_runs", **_line(em, assessment)}
    return {**out, "action": "simulate", "settings": proposed, "seeds": fresh_seeds(s.seed_base, len(history), len(proposed))}


def _decide_two_levels(history, cheap_history, index, bounds, target, tolerance, s: Settings, f: Fidelities) -> dict:
    from demcal.calibrate.multifidelity import CoKriging
    b = check_bounds(bounds)
    d = b.shape[0]
    n_runs = len(history) + len(cheap_history)
    out = {"round": int(index), "runs_so_far": len(history), "cheap_runs_so_far": len(cheap_history),
           "target": float(target), "tolerance": float(tolerance)}
    if index == 0:
        n_hi = s.start_settings or default_start_settings(d)
        if f.cheap_settings < n_hi:
            raise UserError(f"cheap_settings: {f.cheap_settings} is below the expensive start's {n_hi} settings "
                            "(the expensive start is the first points of the cheap one)")
        if n_hi * s.start_seeds > s.max_runs:
            raise UserError(f"max_runs: {s.max_runs} is smaller than the start design's {n_hi * s.start_seeds} runs")
        pts = to_actual(start_design(d, f.cheap_settings, s.seed), b).tolist()
        hi = [p for p in pts[:n_hi] for _ in range(s.start_seeds)]
        lo = [p for p in pts for _ in range(f.cheap_seeds)]
        return {**out, "action": "simulate", "settings": hi + lo,
                "fidelity": ["expensive"] * len(hi) + ["cheap"] * len(lo),
                "seeds": fresh_seeds(s.seed_base, n_runs, len(hi) + len(lo))}
    X_lo, y_lo = history_arrays(cheap_history, b)
    X_hi, y_hi = history_arrays(history, b)
    em = CoKriging(seed=s.seed + index).fit(X_lo, y_lo, X_hi, y_hi)
    assessment = assess(history, b, target, tolerance, s.threshold, s.seed + index, em)
    out["assessment"] = {**asdict(assessment), "rho": em.rho}
    if assessment.stop:
        return {**out, "action": "handover", "reason": "threshold", **_line(em, assessment)}
    proposed = propose(history, b, target, tolerance, s.batch, s.seed + index, s.acquisition,
                       emulator=em, min_spacing=s.min_spacing)
    if len(history) + len(proposed) > s.max_runs:
        return {**out, "action": "handover", "reason": "max_runs", **_line(em, assessment)}
    return {**out, "action": "simulate", "settings": proposed, "fidelity": ["expensive"] * len(proposed),
            "seeds": fresh_seeds(s.seed_base, n_runs, len(proposed))}


def _line(em: Emulator, a: Assessment) -> dict:
    return {"line": handover(em, a.best_coded), "best_setting": a.best_setting}


def run_sequential(simulate, bounds, target: float, tolerance: float, batch: int, seed: int,
                   max_runs: int = 60, threshold: float = 0.9, acquisition: str = "hit",
                   start_settings: int | None = None, start_seeds: int = 2, seed_base: int = 0,
                   min_spacing: float = 0.0):
    """Drive `decide` with `simulate(setting_actual, seed) -> value` until it hands over (the stop
    rule fired, or the next round would exceed max_runs). Returns (last Assessment as a dict, or
    None when not even the start design fits max_runs; rounds)."""
    check_problem(target, tolerance, batch)
    b = check_bounds(bounds)
    s = Settings(batch, seed, max_runs, threshold, acquisition, start_settings, start_seeds, seed_base, min_spacing)
    if (start_settings or default_start_settings(b.shape[0])) * start_seeds > max_runs:
        return None, []              # not even the start design fits max_runs
    rounds: list[Round] = []
    while True:
        history = history_of(rounds)
        d = decide(history, len(rounds), b, target, tolerance, s)
        if rounds:
            rounds[-1].assessment = d["assessment"]
        if d["action"] != "simulate":
            return (rounds[-1].assessment if rounds else None), rounds
        runs = [{"setting": x, "seed": k, "value": float(simulate(np.asarray(x), k))}
                for x, k in zip(d["settings"], d["seeds"])]
        rounds.append(Round(len(rounds), target, tolerance, b.tolist(), seed + len(rounds), d["settings"], d["seeds"], runs))
