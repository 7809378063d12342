# The posterior given both the measured angle and the mat's measured bending strength: the search's
# angle emulator, a GP of the strength from the bending runs over the angle's posterior, the same
# prior points for both (so the narrowing compares like with like).
import json
from pathlib import Path

from demcal.calibrate.posterior import narrowing, sample_posterior, write_posterior
from demcal.calibrate.posterior_inputs import bending_response, search_angle
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
names, bounds, angle, facts = search_angle(smk.input, p)
settings, strengths = [], []
for levels_file in smk.input.bending_levels:
    lv = json.loads(Path(levels_file).read_text())
    point = [float(lv["calibrated"][n]) for n in names]
    for seed in lv["seeds"]:
        res = json.loads((Path(levels_file).parent / "runs" / str(seed) / "result.json").read_text())
        settings.append(point)
        strengths.append(float(res["bending_strength_Pa"]))
b = p.calibration["posterior"]["bending"]
seed = facts["emulator_seed"]
bending = bending_response(settings, strengths, bounds, p.measured_strength, b["measured_sd_Pa"], seed)
alone = sample_posterior([angle], names, bounds, seed=seed)
joint = sample_posterior([angle, bending], names, bounds, seed=seed)
summary = write_posterior(joint, Path(smk.output.json).parent, extra={
    **facts, "second_response": {
        "response": "bending_strength_Pa", "measured": float(p.measured_strength), "measured_sd": float(b["measured_sd_Pa"]),
        "runs": len(strengths), "settings": len(smk.input.bending_levels),
        "seed_noise_sd": float(bending.emulator.noise_sd),
        "strengths_Pa": {"min": min(strengths), "max": max(strengths)}},
    "angle_alone": alone.summary(),
    "narrowing": narrowing(alone, joint)})
print(json.dumps(summary, indent=2))
