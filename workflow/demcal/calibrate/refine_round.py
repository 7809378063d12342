"""One decision of the refine stage from files: the line, the earlier decisions and the runs they
asked for in, the next decision (the JSON refine_decide writes) out. Kept apart from the Snakemake
script so that the file layer is tested without YADE (tests/calibrate/test_refine_files.py)."""
from __future__ import annotations

import json
from pathlib import Path

from demcal.calibrate.line import point_id, round_run_files
from demcal.calibrate.refine import Round
from demcal.calibrate.refine_pooled import RULES
from demcal.files import load_result


def rule_of(line: dict, settings: dict, target: float):
    """The configured rule (calibration.rule) on the refine line."""
    return RULES[settings.get("rule", "one_setting")](
        start=line["start"], direction=line["direction"], model_slope=line["model_slope"], target=float(target),
        tolerance=float(settings["tolerance_deg"]), max_runs=int(settings["max_runs"]),
        first_seeds=int(settings["first_seeds"]), max_seeds=int(settings["max_seeds"]))


def next_decision(line: dict, settings: dict, target: float, seeds: list[int], measure: str,
                  decision_files: list[str | Path]) -> dict:
    rule = rule_of(line, settings, target)
    rounds = []
    for path in decision_files:
        d = json.loads(Path(path).read_text())
        files = round_run_files(d, seeds)
        rounds.append(Round(d["position"], [float(load_result(f)[measure]) for f in files],
                            list(map(float, rule.setting(d["position"])))))
    dec = rule.decide(rounds)
    position = round(dec.position, 6)  # as its point id says: the levels its runs get
    out = {"round": len(rounds), "action": dec.action, "position": position, "point": point_id(position),
           "n_seeds": dec.n_seeds, "seed_offset": dec.seed_offset, "rule": settings.get("rule", "one_setting"),
           "reason": dec.reason, "runs_used": rule.runs_used(rounds)}
    if dec.interval:
        out["interval"] = dict(zip(("mean_deg", "half_width_deg", "runs", "settings"), dec.interval))
    out["rounds"] = [{"position": r.position, "n": r.n, "mean_deg": r.mean, "half_width_deg": r.half_width}
                     for r in rounds]
    return out
