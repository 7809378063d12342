"""`demcal diagnose`, its stages: locate -> weigh (sensitivities, signatures) -> decide -> refit by
re-simulation -> write.

1. locate   the calibrated baseline, N seeds of each test the recordings need, against the recordings
            (demcal.diagnose.locate); nothing flagged: no mismatch, nothing more is simulated;
2. weigh    the baseline parameters' sensitivities (demcal.diagnose.baseline); when re-tuning them
            does not absorb the misfit, the signature (demcal.diagnose.signatures) of every
            candidate acting on a flagged test, on its other tests only where that can change
            the verdict (bounded_signatures); on the same seeds, cached in CACHE;
3. decide   demcal.diagnose.decide's rule on the weighed segments, one test held out (evidence.py);
            a tie the signatures' seed noise made measures its noisiest signature at more seeds and
            decides again (demcal.diagnose.settle, rule 5);
4. refit    the named mechanism (both, for a tie) at the decided strength and re-tuned baseline,
            simulated on the same seeds and located again; up to `refit_steps` Gauss-Newton steps
            while the flagged misfit is not yet halved;
5. write    OUT/diagnosis.json, summary.txt, located_before.json, located_after.json, figures.

Every run lives in CACHE (default OUT/cache): baseline runs are the signatures' 'off' runs, so a
second diagnosis of the same calibration pays only for what it has not seen.
"""
from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from demcal.diagnose import evidence as ev
from demcal.diagnose import signatures as sg
from demcal.diagnose.locate import RULE as LOCATE_RULE
from demcal.diagnose.decide import RULE as DECIDE_RULE
from demcal.diagnose.settle import RULE as SETTLE_RULE
from demcal.diagnose.settle import SETTLE_SEEDS_FACTOR, settle_ties
from demcal.errors import UserError
from demcal.files import write_json_atomic

MECHANISMS = tuple(sg.SETTINGS)
STAGES = 5
CONFIRM_RATIO = 0.5  # a named mechanism is confirmed when its re-simulated refit halves the flagged misfit


@dataclass
class Options:
    recordings: Path
    out: Path
    config: Path | None = None
    profile: str | None = None
    levels: Path | None = None
    seeds: int = 3
    seed_base: int = 101
    cache: Path | None = None
    jobs: int = 2
    alpha: float = 0.05
    parameters: list[str] | None = None
    mechanisms: list[str] | None = None
    locate_only: bool = False
    refit_steps: int = 2
    all_signatures: bool = False  # every candidate's signature on every test (no bound: the check of it)
    cached_only: bool = False  # refuse to simulate: every run must be in the cache (a re-decision from kept runs)


@dataclass
class Setup:
    rec: object
    cfg: dict
    config: Path
    profile: str
    levels: dict
    kinds: set
    params: list
    mechanisms: list[str]
    seeds: list[int]
    cache: Path
    counts: dict = field(default_factory=lambda: {"simulated": 0, "cached": 0})
    used: set = field(default_factory=set)  # every run folder the answer rests on (signature files' runs too)

    def use(self, folders) -> None:
        root = self.cache.resolve()
        for f in folders:
            f = Path(f).resolve()
            self.used.add(str(f.relative_to(root)) if f.is_relative_to(root) else str(f))


def prepare(o: Options, log) -> Setup:
    """Every refusal before any simulation: recordings, config, profile, levels, options."""
    from demcal.config import load_config
    from demcal.diagnose.baseline import baseline_parameters
    from demcal.diagnose.build import needs
    from demcal.diagnose.simulate import seeds
    from demcal.paths import DEFAULT_CONFIG
    from demcal.recordings.load import load_recordings
    from demcal.sim.bending_params import bending_profile
    from demcal.sim.options import levels_file
    from demcal.sim.scaling import resolved_profile
    if o.seeds < 2:
        raise UserError(f"--seeds {o.seeds}: the seed noise needs at least 2")
    if o.jobs < 1:
        raise UserError(f"--jobs {o.jobs}: give at least 1")
    if not 0 < o.alpha < 1:
        raise UserError(f"--alpha {o.alpha}: give a level between 0 and 1, e.g. 0.05")
    if o.refit_steps < 1:
        raise UserError(f"--refit-steps {o.refit_steps}: give at least 1")
    mechanisms = list(o.mechanisms or MECHANISMS)
    for m in mechanisms:
        if m not in sg.SETTINGS:
            raise UserError(f"--mechanisms {m}: not in the library ({', '.join(MECHANISMS)})")
    log(f"stage 1/{STAGES}: reading recordings {o.recordings}")
    rec = load_recordings(o.recordings)  # every bad recording refused here
    log("recorded: " + "; ".join(rec.what()))
    config = Path(o.config or DEFAULT_CONFIG)
    cfg = load_config(config)
    profile = o.profile or cfg["profile"]
    resolved_profile(cfg, profile)
    if o.levels is None:
        raise UserError("--levels is required: the calibrated levels (JSON with a 'calibrated' mapping, e.g. "
                        "results/calibrated/levels.json from the refine stage)")
    levels = levels_file(o.levels)
    kinds = needs(rec)
    if not kinds:
        raise UserError(f"{rec.folder}: nothing to compare (no pile, compression or bending recorded)")
    if "bending" in kinds:
        bending_profile(cfg, profile)
    params = baseline_parameters(cfg, levels, kinds, o.parameters)
    return Setup(rec, cfg, config, profile, levels, kinds, params, mechanisms, seeds(o.seeds, o.seed_base),
                 Path(o.cache) if o.cache else Path(o.out) / "cache")


class Runner:
    """Plans (refusals first) and runs batches of runs in the cache, counting what it paid."""

    def __init__(self, s: Setup, o: Options, log, simulate):
        self.s, self.o, self.log, self.simulate = s, o, log, simulate

    def plan(self, kind: str, cfg: dict, levels: dict, label: str, entry=None):
        from demcal.diagnose.simulate import plan
        folder = sg.run_cache(self.s.cache, kind, label, cfg, self.s.profile, levels, entry)
        return (plan([kind], cfg, self.s.profile, self.s.seeds, levels, folder), cfg, levels)

    def run(self, batches: list, what: str) -> list[dict]:
        from demcal.diagnose.simulate import ensure_batches
        todo = sum(not c for b in batches for *_, c in b[0])
        done = sum(c for b in batches for *_, c in b[0])
        if todo and self.o.cached_only:
            first = next(f for b in batches for _, _, f, _, c in b[0] if not c)
            raise UserError(f"--cached-only: {what} needs {todo} run(s) that are not in the cache {self.s.cache} "
                            f"(the first: {first}); diagnose without --cached-only to simulate them, or refill the "
                            "cache from the archives that should hold them (demcal cache unpack)")
        self.s.counts["simulated"] += todo
        self.s.counts["cached"] += done
        self.s.use(f for b in batches for _, _, f, _, _ in b[0])
        self.log(f"{what}: {todo} run(s) to simulate, {done} cached ({self.o.jobs} at a time)")
        return ensure_batches(batches, self.s.profile, log=self.log, simulate=self.simulate, jobs=self.o.jobs)


def _located(s: Setup, folders: dict, alpha: float, log):
    from demcal.diagnose.locate_cli import located
    return located(s.rec, folders, alpha=alpha, log=log)


def baseline_folders(s: Setup, runner: Runner) -> dict:
    batches = [runner.plan(k, s.cfg, s.levels, "off") for k in sorted(s.kinds, key=("repose", "bending").index)]
    out: dict = {}
    for b in runner.run(batches, "baseline (the calibrated model)"):
        out.update(b)
    return out


def sensitivities(s: Setup, runner: Runner, t: ev.Table, base: dict, log) -> tuple[np.ndarray, list[str]]:
    """J (segments x baseline parameters, per coded unit) from one batch of shifted runs."""
    from demcal.diagnose.baseline import applied
    notes: list[str] = []
    shifted, batches = [], []
    for i, p in enumerate(s.params):
        coded = [0.0] * len(s.params)
        coded[i] = p.step
        cfg, lv = applied(s.cfg, s.levels, s.params, coded)
        for kind in [k for k in p.tests if k in s.kinds]:
            shifted.append((p, kind, len(batches)))
            batches.append(runner.plan(kind, cfg, lv, f"{p.name}{'+' if p.step > 0 else '-'}"))
    log(f"stage 2/{STAGES}: sensitivities of {', '.join(p.name for p in s.params)}")
    done = runner.run(batches, "sensitivities")
    J = np.zeros((len(t.keys), len(s.params)))
    for p, kind, b in shifted:
        rows = [{"test": seg.test, "segment": seg.name, **sg.effect(seg.sim, seg.rec, p.step)}
                for seg in sg.segments_of(kind, base[kind], done[b][kind])]
        col, missing = ev.line_up(t, rows, "per_unit")
        J[:, s.params.index(p)] += col
        notes += [f"sensitivity to {p.name} not measured at {x} (a seed had no value): taken as 0" for x in missing]
    return J, notes


KIND_OF_TEST = {"pile": "repose", "compression": "bending", "bending": "bending"}


def flagged_test_kinds(t: ev.Table) -> set[str]:
    """The simulation kinds (repose, bending) of the tests with a flagged segment."""
    return {KIND_OF_TEST[k[0]] for k, f in zip(t.keys, t.flagged) if f}


def worth_measuring(s: Setup, t: ev.Table) -> tuple[list[str], dict[str, str]]:
    """The candidates whose signature is measured: those acting on a test with a flagged segment.
    One acting on none of them has no gain there (decide's rule 3 needs half of it there), so it
    is left out unmeasured, with the reason."""
    flagged_kinds = flagged_test_kinds(t)
    keep = [m for m in s.mechanisms if set(sg.SETTINGS[m].tests) & flagged_kinds]
    why = {m: f"acts on {', '.join(sg.SETTINGS[m].tests)} only, where nothing is flagged: it cannot explain the "
              "flagged segments (not measured)" for m in s.mechanisms if m not in keep}
    return keep, why


def signature_seeds(s: Setup, m: str, kind: str, more: frozenset = frozenset()) -> list[int]:
    """The seeds of m's signature on a test kind: the diagnosis' own, or (rule 5, settle_ties)
    SETTLE_SEEDS_FACTOR times as many from the same base when (m, kind) is in `more`."""
    from demcal.diagnose.simulate import seeds
    if (m, kind) not in more:
        return s.seeds
    return seeds(SETTLE_SEEDS_FACTOR * len(s.seeds), s.seeds[0])


def signatures_of(s: Setup, runner: Runner, t: ev.Table, mechanisms: list[str], log,
                  kinds: set | None = None, more: frozenset = frozenset()) -> tuple[dict, dict, dict]:
    """({mechanism: signature per unit strength on the table's segments}, {mechanism: its standard
    errors, same units}, {mechanism: notes}), on the tests of `kinds` only when given (0 on the
    others), every run in one batch; (mechanism, kind) pairs in `more` at more seeds (signature_seeds)."""
    from demcal.diagnose import twin_setting as ts
    kinds = s.kinds if kinds is None else kinds
    notes: dict = {}
    parts = [(m, kind) for m in mechanisms for kind in sg.SETTINGS[m].tests if kind in kinds]
    batches = [pair for m, kind in parts
               for per_kind in [sg.batches(m, s.cfg, s.profile, s.levels, signature_seeds(s, m, kind, more), s.cache,
                                           tests={kind})]
               for kind_pair in per_kind.values() for pair in kind_pair]
    log(f"stage 2/{STAGES}: signatures of {', '.join(mechanisms)}"
        + ("" if kinds == s.kinds else f" on {', '.join(sorted(kinds))}")
        + "".join(f"; {m} on {kind} at {len(signature_seeds(s, m, kind, more))} seeds" for m, kind in parts
                  if (m, kind) in more))
    runner.run(batches, "signatures")
    sigs, ses = {}, {}
    for m in mechanisms:
        rows = [r for mm, kind in parts if mm == m
                for r in sg.measure(m, s.cfg, s.profile, s.levels, signature_seeds(s, m, kind, more), s.cache,
                                    tests={kind}, simulate=False, log=log)]
        st = sg.SETTINGS[m]
        top = ts.documented_range(m)[1]
        # per unit of the parameter -> per unit strength (1 = the top of the documented range)
        sigs[m], missing = ev.line_up(t, rows, "per_unit", scale=top - st.off)
        ses[m], _ = ev.line_up(t, rows, "se", scale=(top - st.off) / (st.on - st.off))
        for mm, kind in parts:
            path = sg.signature_file(s.cache, m, kind, s.cfg, s.profile, s.levels, signature_seeds(s, m, kind, more))
            if mm == m and path.is_file():
                s.use(f for side in json.loads(path.read_text()).get("runs", {}).values() for f in side)
        notes[m] = [f"signature of {m} not measured at {x} (a seed had no value): taken as 0" for x in missing]
    return sigs, ses, notes


def bounded_signatures(s: Setup, runner: Runner, t: ev.Table, mechanisms: list[str], common: dict,
                       log, more: frozenset = frozenset()) -> tuple[dict, dict, list[str], dict]:
    """The candidates' signatures, each test's paid only where it can change the verdict
    (docs/diagnosis.md, "Signatures only where they can change the verdict"): every candidate is
    measured first on the tests with a flagged segment; one acting on other tests too (a pile
    signature costs ~5-25 min of a core) is measured there only while its dAIC, bounded from the
    flagged tests' segments alone, could still make it the named mechanism or a tie's partner
    (decide.signatures_that_matter). Returns (signatures, their standard errors, notes, {left out: why})."""
    from demcal.diagnose.decide import AIC_GAIN, TIE_AIC, TIE_WINS, signatures_that_matter
    flagged_kinds = flagged_test_kinds(t)
    known = np.array([KIND_OF_TEST[k[0]] in flagged_kinds for k in t.keys])
    first, first_se, notes = signatures_of(s, runner, t, mechanisms, log, kinds=flagged_kinds, more=more)
    others = {m: sorted((set(sg.SETTINGS[m].tests) & s.kinds) - flagged_kinds) for m in mechanisms}

    def completed(m):
        def run():
            full, full_se, by_m = signatures_of(s, runner, t, [m], log, more=more)
            notes[m] = by_m[m]
            return full[m], full_se[m]
        return run

    sigs, ses, left = signatures_that_matter(t.residual, t.se, t.names, first=first, first_se=first_se, known=known,
                                        rest={m: completed(m) for m in mechanisms if others[m]}, **common)
    why = {}
    for m, (bound, best) in left.items():
        why[m] = (f"measured on {', '.join(sorted(flagged_kinds))} only: its dAIC can be at most {bound:.1f} whatever "
                  f"its {', '.join(others[m])} signature, "
                  + (f"below the {AIC_GAIN:g} acceptance needs" if best is None or bound < AIC_GAIN
                     else f"not within {TIE_AIC:g} of the best accepted candidate's {best:.1f}, which beats "
                          f"even that bound in at least {100 * TIE_WINS:.0f} % of the signature draws")
                  + f": it cannot change the verdict ({', '.join(others[m])} runs not paid)")
        log(f"signature of {m}: {why[m]}")
    return sigs, ses, [n for m in sigs for n in notes[m]], why


def decide_with_signatures(s: Setup, runner: Runner, t: ev.Table, common: dict, o: Options, log):
    """Stages 2 (signatures) and 3 (decide, rule 5 included) once re-tuning alone does not absorb
    the misfit. Returns (decision, signatures, their se, {notes, not_measured, settled})."""
    from demcal.diagnose.decide import decide
    measured, skipped = worth_measuring(s, t)
    weighed = {"notes": [], "pruned": {}, "paid": []}

    def measure(more=frozenset()):
        n0 = s.counts["simulated"]
        if not measured:
            sigs, ses, notes, pruned = {}, {}, [], {}
        elif o.all_signatures:
            sigs, ses, by_m = signatures_of(s, runner, t, measured, log, more=more)
            notes, pruned = [n for m in sigs for n in by_m[m]], {}
        else:
            sigs, ses, notes, pruned = bounded_signatures(s, runner, t, measured, common, log, more=more)
        weighed.update(notes=notes, pruned=pruned)
        weighed["paid"].append(s.counts["simulated"] - n0)
        return sigs, ses

    def decide_on(sigs, ses):
        return decide(t.residual, t.se, t.names, signatures=sigs, signature_se=ses, **common)

    sigs, ses = measure()
    held_test = ev.held_out_test(t)
    log(f"stage 3/{STAGES}: deciding among {', '.join(sigs) or 'no candidate'} on {len(t.keys)} segments "
        f"({int(t.flagged.sum())} flagged), held out: {held_test or 'none (one test only)'}")
    dec = decide_on(sigs, ses)
    dec, sigs, ses, rounds, _ = settle_ties(dec, sigs, ses, kind_of=lambda k: KIND_OF_TEST[t.keys[k][0]],
                                            measure=measure, decide_again=decide_on, log=log)
    for r, paid in zip(rounds, weighed["paid"][1:]):
        r["runs_simulated"] = paid
    return dec, sigs, ses, {"notes": weighed["notes"], "not_measured": {**skipped, **weighed["pruned"]},
                            "settled": rounds}


def entry_at(m: str, strength: float) -> dict | None:
    """The mechanism's entry at a strength on the signature's own setting (its other settings kept),
    the main parameter at off + strength (top - off)."""
    from demcal.diagnose import twin_setting as ts
    if strength <= 0:
        return None
    st = sg.SETTINGS[m]
    value = st.off + float(strength) * (ts.documented_range(m)[1] - st.off)
    entry = copy.deepcopy(st.entry)
    name, _, sub = st.parameter.partition(".")
    if sub:
        entry[name][sub] = value
    else:
        entry[name] = value
    return entry


INPUT_DECIMALS = 9  # fitted coded steps and strengths are simulated at this many decimals


def refit(s: Setup, runner: Runner, t: ev.Table, J, sig, m: str | None, a, b: float, log, steps: int,
          base: dict, done, stage: int = 4):
    """Re-simulate at a decided setting (mechanism m at strength b, or none: m None, the baseline
    alone; baseline parameters at coded steps a), located again; Gauss-Newton steps on the same J
    and signature while done(fit) is False. Returns the steps' record and the last runs' rows etc."""
    from scipy.optimize import lsq_linear
    from demcal.diagnose.baseline import applied
    a = np.array(a, float)
    sig = np.zeros(len(t.keys)) if sig is None else sig
    lower = np.array([p.lower for p in s.params])
    upper = np.array([p.upper for p in s.params])
    flagged_keys = [k for k, f in zip(t.keys, t.flagged) if f]
    what = m or "the baseline parameters alone"
    label = f"refit-{m}" if m else "refit-baseline"
    history = []
    for step in range(1, steps + 1):
        # the fitted step comes out of a least-squares solve whose last bits follow the machine's
        # BLAS kernels (1 ulp apart between two sessions, 2026-12-24: a different run key, and in a
        # chaotic packing a different pile); rounded to 1e-9 of the coded range, every machine runs
        # the same setting and a kept run cache serves them all
        a, b = np.round(a, INPUT_DECIMALS), round(float(b), INPUT_DECIMALS)
        cfg, lv = applied(s.cfg, s.levels, s.params, a)
        entry = entry_at(m, b) if m else None
        cfg = sg.mechanism_config(cfg, entry)
        log(f"stage {stage}/{STAGES}: refit of {what}, step {step}/{steps}: " + (f"strength {b:.3f}, " if m else "")
            + ", ".join(f"{p.name} {p.value(x):.4g}" for p, x in zip(s.params, a)))
        # a test that neither the mechanism nor a moved parameter acts on keeps the baseline's runs
        # (e.g. hold_relaxation's piles: no hold in a repose test, the same physics, only another chaos)
        rerun = [k for k in sorted(s.kinds, key=("repose", "bending").index)
                 if (m and k in sg.SETTINGS[m].tests) or any(x != 0 and k in p.tests for p, x in zip(s.params, a))]
        batches = [runner.plan(k, cfg, lv, label, entry) for k in rerun]
        folders: dict = {k: v for k, v in base.items() if k not in rerun}
        for bb in runner.run(batches, f"refit of {what}, step {step}" + (
                f" (baseline runs kept for {', '.join(sorted(folders))}: nothing acting on it moved)" if folders else "")):
            folders.update(bb)
        rows, text, built, repose, bending = _located(s, folders, runner.o.alpha, log)
        fit = ev.misfit(rows, flagged_keys)
        history.append({"step": step, "strength": b, "baseline_coded": a.tolist(),
                        "baseline": {p.name: p.value(x) for p, x in zip(s.params, a)}, "fit": fit,
                        "folders": {k: [str(f) for f in v] for k, v in folders.items()}})
        log(f"refit of {what}, step {step}: flagged misfit {fit['flagged']:.1f}, all {fit['overall']:.1f}")
        if done(fit) or step == steps:
            return history, rows, text, built, repose, bending
        # the residual left, fitted again on the same linearisation from where we are
        t2 = ev.table(rows)
        r2, _ = ev.line_up(t, [{"test": k[0], "segment": k[1], "d": d} for k, d in zip(t2.keys, t2.residual)], "d")
        cols, lo, hi = [J], lower - a, upper - a
        if m:
            cols, lo, hi = [J, sig[:, None]], np.append(lo, -b), np.append(hi, 1.0 - b)
        A = np.hstack(cols) / t.se[:, None]
        d = lsq_linear(A, r2 / t.se, bounds=(np.minimum(lo, 0.0), np.maximum(hi, 0.0)), method="bvls").x
        a = a + d[:len(s.params)]
        if m:
            b = float(np.clip(b + d[-1], 0.0, 1.0))


def _intervals(s: Setup, t: ev.Table, J, sig, cand) -> dict:
    from demcal.diagnose import twin_setting as ts
    from demcal.diagnose.decide import standard_errors
    se = standard_errors(t.se, J, sig)
    out = {}
    for p, a, e in zip(s.params, cand.fit.baseline_step, se[:-1]):
        out[p.name] = {"value": p.value(a), "calibrated": p.x0, "what": p.words,
                       "interval_95": [p.value(a - 1.96 * e), p.value(a + 1.96 * e)] if np.isfinite(e) else None}
        if not np.isfinite(e):
            out[p.name]["note"] = "not identified: it moves none of the weighed segments (kept at its calibrated value)"

    st = sg.SETTINGS[cand.name]
    span = ts.documented_range(cand.name)[1] - st.off
    b, e = cand.fit.strength, se[-1]
    out["strength"] = {"value": b, "interval_95": [max(0.0, b - 1.96 * e), min(1.0, b + 1.96 * e)],
                       "parameter": st.parameter, "parameter_value": st.off + b * span,
                       "what": "share of the documented range's top (0 = off)"}
    return out


def _candidate_dict(s, t, J, sigs, c) -> dict:
    return {"name": c.name, "score": {"d_aic": c.d_aic, "flagged_share": c.flagged_share},
            "accepted": c.accepted, "why": c.why, "parameters": _intervals(s, t, J, sigs[c.name], c),
            "fit": {"chi2_linear": c.fit.chi2}, "best_wins_in_draws": c.best_wins,
            "held_out": {"gain": c.held_out_gain, "prediction_chi2": c.held_out_chi2, "limit": c.held_out_limit}}


def cannot_tell(s: Setup, t: ev.Table, rows: list[dict]) -> list[str]:
    """What numbers alone cannot tell (said in the summary)."""
    out = []
    strength = next((r for r in rows if (r["test"], r["segment"]) == ("bending", "strength")
                     and r["test_kind"] == "standardised residual" and "sim_mean" in r), None)
    p = len(s.params)
    if len(t.keys) <= p:
        out.append(f"From {len(t.keys)} recorded number(s) and {p} re-tunable baseline parameters "
                   f"({', '.join(x.name for x in s.params)}) no mechanism can be told from a parameter error: "
                   "any such mismatch is absorbed by re-tuning. Pile photos and compression and bending curves "
                   "give the segments (hold decay, pre-peak, flanks) that separate the candidates.")
    if not s.rec.photos and s.rec.angle_deg is not None:
        out.append("The pile is known by its angle only: the flanks, crest and toe of a photo are not compared.")
    if s.rec.bending_strength_Pa is not None and not s.rec.bending_curves and not s.rec.compression_curves:
        measured = "" if strength is None else (
            f" (here recorded {strength['rec_mean']:.0f} Pa against {strength['sim_mean']:.0f} Pa simulated, "
            f"{(strength['sim_mean'] / strength['rec_mean'] - 1):+.0%}, {abs(strength['statistic']):.2f} standard errors: "
            + ("within the seed noise" if not strength["flagged"] else "beyond the noise") + ")")
        out.append("The mat is known by its bending strength only" + measured + ": whether a shortfall there is "
                   "consolidation-dependent adhesion (what the paper's authors suspected) or a bond-strength "
                   "parameter cannot be told from one number; the compression curve's hold decay and the bending "
                   "curve's stiffness and pre-peak can tell them apart (docs/mechanisms.md, Signatures).")
    return out


def diagnose(o: Options, *, simulate=None, log=print) -> dict:
    from demcal.diagnose.decide import NAMED, NO_MISMATCH, PARAMETER_ERROR, TIE, decide
    t0 = time.time()
    s = prepare(o, log)
    runner = Runner(s, o, log, simulate)
    out = Path(o.out)
    log(f"stage 1/{STAGES}: locate, {len(s.seeds)} seeds ({s.seeds[0]}..{s.seeds[-1]}) of "
        f"{', '.join(sorted(s.kinds))} at profile {s.profile}; runs in {s.cache}")
    base = baseline_folders(s, runner)
    rows, text, built, repose, bending = _located(s, base, o.alpha, log)
    t = ev.table(rows)
    located = [{k: r.get(k) for k in ("test", "segment", "test_kind", "statistic", "p_value", "p_adjusted",
                                       "direction")} for r in rows if r["flagged"]]
    flagged_keys = [k for k, f in zip(t.keys, t.flagged) if f]
    fit_before = ev.misfit(rows, flagged_keys)
    log(f"located: {len(located)} of {len(rows)} rows flagged" + (": " + "; ".join(
        f"{r['test']}: {r['segment']} ({r['test_kind']}, adjusted p {r['p_adjusted']:.2g})" for r in located)
        if located else ""))
    result = {"mismatch": bool(located), "located": located, "mechanism": None, "verdict": None, "confirmed": None,
              "candidates": [], "fit_before": fit_before, "fit_after": None, "held_out": None,
              "located_summary": text, "not_weighed": t.left_out, "notes": [],
              "recordings": str(s.rec.folder), "recorded": s.rec.what(), "config": str(s.config),
              "profile": s.profile, "levels": s.levels, "levels_file": str(o.levels), "seeds": s.seeds,
              "baseline_parameters": [p.name for p in s.params], "library": s.mechanisms,
              "cache": str(s.cache), "locate_rule": LOCATE_RULE,
              "decide_rule": DECIDE_RULE, "settle_rule": SETTLE_RULE}
    after = None
    if o.locate_only or not located:
        result["verdict"] = "located only" if o.locate_only else "no structural mismatch"
        words = text + cannot_tell(s, t, rows)
        if not located:
            words.append("No structural mismatch: nothing differs beyond the noise, so no mechanism is sought.")
    else:
        J, notes = sensitivities(s, runner, t, base, log)
        result["notes"] += notes
        settled_words: list[str] = []
        held_test = ev.held_out_test(t)
        common = dict(baseline_sensitivity=J, baseline_lower=[p.lower for p in s.params],
                      baseline_upper=[p.upper for p in s.params], flagged=t.flagged,
                      held_out=None if held_test is None else t.mask(held_test), alpha=o.alpha)
        dec = decide(t.residual, t.se, t.names, signatures={}, **common)
        sigs: dict = {}
        if dec.verdict not in (NO_MISMATCH, PARAMETER_ERROR) and np.any(dec.baseline.baseline_step != 0):
            # the linear baseline refit leaves a misfit: re-simulate it before blaming physics (the
            # response is not linear over a large step)
            limit = float(stats.chi2.ppf(1 - o.alpha, max(len(t.keys) - len(s.params), 1)))
            hist, rows_b, *_ = refit(s, runner, t, J, None, None, dec.baseline.baseline_step, 0.0, log,
                                     o.refit_steps, base, lambda fit: fit["overall"] <= limit, stage=2)
            result["baseline_resimulated"] = {"steps": hist, "limit": limit}
            if hist[-1]["fit"]["overall"] <= limit:
                dec.verdict, dec.mechanism = PARAMETER_ERROR, None
                dec.summary = (f"No structural mismatch shown: re-tuning the baseline parameters, re-simulated, "
                               f"brings every weighed segment within noise (sum of squared standardised residuals "
                               f"{fit_before['overall']:.1f} -> {hist[-1]['fit']['overall']:.1f}, below {limit:.1f}) "
                               f"at " + ", ".join(f"{k} {v:.4g}" for k, v in hist[-1]["baseline"].items())
                               + ": a parameter error, re-calibrate.")
        if dec.verdict not in (NO_MISMATCH, PARAMETER_ERROR):  # re-tuning alone does not absorb it
            dec, sigs, ses, weighed = decide_with_signatures(s, runner, t, common, o, log)
            if weighed["settled"]:
                result["settled"] = weighed["settled"]
                settled_words = [
                    f"A tie made by the signatures' seed noise ({r['before']['summary'].split(';')[0][len('A tie: '):]}) "
                    f"was measured again: {r['mechanism']}'s {r['kind']} signature at {SETTLE_SEEDS_FACTOR} x "
                    f"{len(s.seeds)} seeds ({r['runs_simulated']} runs), its noisiest value "
                    f"{r['before']['signature']:.3g} (se {r['before']['se']:.2g}) -> {r['after']['signature']:.3g} "
                    f"(se {r['after']['se']:.2g}); the verdict is then {r['after']['verdict']}"
                    + (f" ({r['after']['mechanism']})." if r["after"]["mechanism"] else ".") for r in weighed["settled"]]
            result["not_measured"] = weighed["not_measured"]
            result["notes"] += weighed["notes"]
        else:
            log(f"stage 3/{STAGES}: {dec.verdict}: no signature needed")
        result["verdict"], result["mechanism"] = dec.verdict, dec.mechanism
        result["candidates"] = [_candidate_dict(s, t, J, sigs, c) for c in dec.candidates]
        result["baseline_refit"] = {"chi2_linear": dec.baseline.chi2, "coded": dec.baseline.baseline_step.tolist()}
        result["separating_segment"] = dec.separating_segment
        words = text + settled_words + [dec.summary] + cannot_tell(s, t, rows)
        refits = [c for c in dec.candidates if c.accepted][: (2 if dec.verdict == TIE else 1)] \
            if dec.verdict in (NAMED, TIE) else []
        for c in refits:
            history, rows_a, text_a, built_a, repose_a, bending_a = refit(
                s, runner, t, J, sigs[c.name], c.name, c.fit.baseline_step, c.fit.strength, log, o.refit_steps, base,
                lambda fit: fit["flagged"] <= CONFIRM_RATIO * fit_before["flagged"])
            next(x for x in result["candidates"] if x["name"] == c.name)["resimulated"] = history
            if after is None:
                after = (c.name, rows_a, built_a, repose_a, bending_a, history[-1]["fit"])
        if after is not None:
            name, rows_a, _, _, _, fit_a = after
            result["fit_after"] = {**fit_a, "mechanism": name}
            top = next(c for c in dec.candidates if c.name == name)
            result["held_out"] = {"test": held_test, "gain": top.held_out_gain, "prediction_chi2": top.held_out_chi2,
                                  "limit": top.held_out_limit,
                                  "passed": None if held_test is None else bool(
                                      (top.held_out_gain or 0) > 0 or top.held_out_chi2 <= top.held_out_limit)}
            ratio = fit_a["flagged"] / fit_before["flagged"] if fit_before["flagged"] > 0 else float("nan")
            result["confirmed"] = bool(ratio <= CONFIRM_RATIO)
            words.append(f"Re-simulated with {name} refitted: the misfit in the flagged segments went from "
                         f"{fit_before['flagged']:.1f} to {fit_a['flagged']:.1f} ({ratio:.0%} of before), overall "
                         f"{fit_before['overall']:.1f} -> {fit_a['overall']:.1f} over {fit_a['n']} segments: "
                         + ("confirmed (at least halved)." if result["confirmed"] else
                            "NOT confirmed by re-simulation (not halved): read the name as a hypothesis, and check "
                            "the refitted setting with more seeds."))
        words += [f"Note: {n}." for n in result["notes"]]
    result["summary"] = " ".join(w for w in words if w)
    result["runs"] = dict(s.counts)
    result["run_folders"] = sorted(s.used)  # relative to the cache
    result["wall_time_s"] = round(time.time() - t0, 1)
    _write(out, result, rows, text, built, s, repose, bending, after)
    log(f"stage 5/{STAGES}: wrote {out / 'diagnosis.json'} ({s.counts['simulated']} runs simulated, "
        f"{s.counts['cached']} cached, {result['wall_time_s']:.0f} s)")
    return result


def _write(out: Path, result, rows, text, built, s: Setup, repose, bending, after) -> None:
    """diagnosis.json, summary.txt, misfit.png (always), before/ and after/ (located rows and
    figures), and every figure once more in figures/ as before_*.png / after_*.png (the report's)."""
    import shutil
    from demcal.diagnose import figures
    from demcal.diagnose.locate_cli import _write_outputs
    out.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(out / "figures", ignore_errors=True)
    shutil.rmtree(out / "after", ignore_errors=True)  # a rerun without a refit must not keep an old one
    (out / "figures").mkdir()
    sets = {"before": _write_outputs(out / "before", rows, text, built, s.rec, repose, bending)}
    if after is not None:
        name, rows_a, built_a, repose_a, bending_a, _ = after
        sets["after"] = _write_outputs(out / "after", rows_a, [], built_a, s.rec, repose_a, bending_a)
    result["figures"] = {}
    for when, paths in sets.items():
        result["figures"][when] = []
        for f in paths:
            shutil.copyfile(f, out / "figures" / f"{when}_{f.name}")
            result["figures"][when].append(f"figures/{when}_{f.name}")
    figures.misfit_figure(result["fit_before"], result["fit_after"], out / "misfit.png")
    result["figures"]["misfit"] = "misfit.png"
    (out / "summary.txt").write_text(result["summary"] + "\n")
    write_json_atomic(out / "diagnosis.json", json.loads(json.dumps(result, default=_plain)))


def _plain(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, Path):
        return str(x)
    raise TypeError(f"not JSON: {type(x)}")
