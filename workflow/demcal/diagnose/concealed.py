"""Concealed signatures: a mechanism's signature as a calibration would leave it (docs/diagnosis.md,
"What the missed cases share"). The mechanism at strength S_c, the baseline re-tuned until the
headline numbers (mean repose angle, bending peak) match the calibrated model's again within the
seed noise, by the twins' own secant loops (demcal.diagnose.conceal; X9 on the angle, the mat
bonds' force_factor on the peak), on the diagnosis' seeds and paired with its baseline runs.
Signature = (concealed runs - baseline runs) / S_c per segment, se from the paired seeds.

The plain signature (demcal.diagnose.signatures) is the mechanism's effect at the calibrated levels,
and the linear refit subtracts the baseline's absorption to first order; when a twin hides a large
effect by a large move (X9 halved) the terms that picture drops are what is left to see. This
module measures that remainder directly. An experiment (benchmarks/concealed_signatures.py), not
yet a rule of `demcal diagnose`."""
from __future__ import annotations

import copy

import numpy as np

from demcal.diagnose import evidence as ev
from demcal.diagnose import signatures as sg

S_C = 0.5  # fixed before any run: the secant through 0 and the range's middle (docs)


def _headline(kind: str, folders) -> np.ndarray:
    from demcal.diagnose.twin import headline
    return headline(kind, folders)


def with_force_factor(cfg: dict, ff: float) -> dict:
    out = copy.deepcopy(cfg)
    out["bending_test"]["bonds"]["force_factor"] = float(ff)
    return out


def concealed_signature(s, runner, t: ev.Table, m: str, base: dict, log, strength: float = S_C,
                        max_steps: int = 4) -> tuple[np.ndarray, np.ndarray, dict]:
    """(signature per unit strength on t's segments, its se, the concealment record) of mechanism m.
    s, runner: the diagnosis' Setup and Runner; base: its baseline folders {kind: [folders]}."""
    from demcal.diagnose.conceal import secant_conceal
    from demcal.diagnose.diagnosis import entry_at
    from demcal.diagnose.twin import (ANGLE_FACTOR, ANGLE_FLOOR_DEG, ANGLE_PRIOR_SLOPE, FORCE_FACTOR_SPAN,
                                      PEAK_FLOOR_SHARE, paired_gap)
    st = sg.SETTINGS[m]
    entry = entry_at(m, strength)
    cfg_on = sg.mechanism_config(s.cfg, entry)
    levels = dict(s.levels)
    label = f"concealed-{m}-{strength:g}"
    record: dict = {"mechanism": m, "strength": strength}
    on: dict = {}

    def runs(kind, cfg, lv):
        [done] = runner.run([runner.plan(kind, cfg, lv, label, entry)], f"concealed signature of {m}, {kind}")
        return done[kind]

    kinds = [k for k in ("repose", "bending") if k in st.tests and k in s.kinds]
    if "repose" in kinds:
        f = s.cfg["factors"][ANGLE_FACTOR]
        base_angle = _headline("repose", base["repose"])
        seen: dict = {}

        def angle_gap(x):
            seen[x] = runs("repose", cfg_on, {**levels, ANGLE_FACTOR: x})
            return paired_gap(_headline("repose", seen[x]), base_angle)

        log(f"concealed signature of {m} at strength {strength:g}: re-tuning {ANGLE_FACTOR} on the mean angle")
        ang = secant_conceal(ANGLE_FACTOR, angle_gap, float(levels[ANGLE_FACTOR]), prior_slope=ANGLE_PRIOR_SLOPE,
                             bounds=(float(f["low"]), float(f["high"])), floor=ANGLE_FLOOR_DEG, max_steps=max_steps,
                             log=log)
        levels[ANGLE_FACTOR] = ang.x
        on["repose"] = seen[ang.x] if ang.x in seen else runs("repose", cfg_on, levels)
        record["angle"] = ang.to_dict()
    if "bending" in kinds:
        ff0 = float(s.cfg["bending_test"]["bonds"]["force_factor"])
        base_peak = _headline("bending", base["bending"])
        seen_b: dict = {}

        def peak_gap(ff):
            seen_b[ff] = runs("bending", with_force_factor(cfg_on, ff), levels)
            return paired_gap(_headline("bending", seen_b[ff]), base_peak)

        log(f"concealed signature of {m} at strength {strength:g}: re-tuning the mat bonds' force_factor on the peak")
        peak = secant_conceal("bending_test.bonds.force_factor", peak_gap, ff0, prior_slope=base_peak.mean() / ff0,
                              bounds=(ff0 / FORCE_FACTOR_SPAN, ff0 * FORCE_FACTOR_SPAN),
                              floor=PEAK_FLOOR_SHARE * base_peak.mean(), max_steps=max_steps, log=log)
        on["bending"] = seen_b[peak.x] if peak.x in seen_b else runs("bending", with_force_factor(cfg_on, peak.x), levels)
        record["peak"] = peak.to_dict()
    rows = []
    for kind in kinds:
        for seg in sg.segments_of(kind, base[kind], on[kind]):
            rows.append({"test": seg.test, "segment": seg.name,
                         **sg.effect(seg.sim, seg.rec, strength, max(seg.sim_step, seg.rec_step))})
    sig, missing = ev.line_up(t, rows, "per_unit")
    se, _ = ev.line_up(t, rows, "se", scale=1.0 / strength)
    record["levels"] = levels
    record["not_measured"] = missing
    record["runs"] = {k: [str(f) for f in v] for k, v in on.items()}
    return sig, se, record
