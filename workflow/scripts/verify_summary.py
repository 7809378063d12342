# results/verify/summary.json: mean, spread and relative error of the runs at the optimum.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
import json
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from _log import to_log  # noqa: E402
from demcal.workflow_tables import load_result, verification_summary  # noqa: E402

smk = snakemake  # noqa: F821
to_log(smk)
opt = json.loads(Path(smk.input.optimum).read_text())
rows = []
for seed, path in zip(smk.params.seeds, smk.input.results):
    r = load_result(path)
    assert int(r["seed"]) == int(seed), (path, r["seed"], seed)
    for k, v in opt["calibrated"].items():
        assert abs(r["factor_levels"][k] - v) <= 1e-8 * max(1, abs(v)), (path, k)
    rows.append({"seed": seed, "angle_deg": r["angle_deg"], "angle_image_deg": r["angle_image_deg"],
                 "angle_left_deg": r["angle_left_deg"], "angle_right_deg": r["angle_right_deg"],
                 "n_particles": r["n_particles"], "wall_time_s": r["wall_time_s"]})
detail = pd.DataFrame(rows)
detail.to_csv(smk.output.detail, index=False)
m = smk.params.measure
detail[["seed", m]].rename(columns={m: "repose_angle_deg"}).to_csv(smk.output.runs, index=False)
s = verification_summary(opt["calibrated"], opt["predicted_deg"], smk.params.target, list(detail[m]),
                         list(detail["seed"]), m)
Path(smk.output.summary).write_text(json.dumps(s, indent=2))

fig, ax = plt.subplots(figsize=(6, 4))
ax.bar([str(x) for x in detail["seed"]], detail[m], color="tab:blue", label="simulated (per seed)")
ax.axhline(s["target_deg"], color="k", lw=2, label=f"measured target {s['target_deg']:.2f}")
ax.axhline(s["simulated_mean_deg"], color="tab:red", ls="--",
           label=f"simulated mean {s['simulated_mean_deg']:.2f} ({s['relative_error_percent']:.1f} % off)")
ax.axhline(s["predicted_deg"], color="tab:green", ls=":", label=f"model prediction {s['predicted_deg']:.2f}")
ax.set_xlabel("seed")
ax.set_ylabel("angle of repose (deg)")
ax.set_ylim(0, max(detail[m].max(), s["target_deg"]) * 1.3)
ax.legend(fontsize=8, loc="upper right")
ax.set_title("Verification at the calibrated parameters")
fig.tight_layout()
fig.savefig(smk.output.figure, dpi=130)
print(json.dumps(s, indent=2))
