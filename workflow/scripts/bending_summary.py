# results/bending/: summary.json, runs.csv, the seeds' stress curves and the broken mats on one sheet.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
import json
import math
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from _log import to_log  # noqa: E402
from demcal.bending_compare import read_curve  # noqa: E402
from demcal.bending_summary import mean_curve, summarize  # noqa: E402
from demcal.workflow_tables import load_result  # noqa: E402

smk = snakemake  # noqa: F821
to_log(smk)
p = smk.params
opt = json.loads(Path(smk.input.optimum).read_text())
runs = []
for seed, res_path, curve_path in zip(p.seeds, smk.input.results, smk.input.curves):
    r = load_result(res_path)
    assert int(r["seed"]) == int(seed), (res_path, r["seed"], seed)
    for k, v in opt["calibrated"].items():  # the mat was made at the verified optimum
        assert abs(r["factor_levels"][k] - v) <= 1e-8 * max(1, abs(v)), (res_path, k)
    runs.append({**r, "curve": read_curve(curve_path)})
measured = read_curve(smk.input.measured_curve) if smk.input.get("measured_curve") else None
s = summarize(runs, p.measured_peak, p.paper_simulated, measured, p.profile)
s["calibrated"] = opt["calibrated"]
s["measured_curve_csv"] = smk.input.get("measured_curve")
Path(smk.output.summary).write_text(json.dumps(s, indent=2))
pd.DataFrame([{k: r[k] for k in ("seed", "bending_strength_Pa", "peak_displacement_m", "max_compression_force_N",
                                 "springback_m", "wall_time_s")} for r in runs]).to_csv(smk.output.runs, index=False)

fig, ax = plt.subplots(figsize=(6.5, 4.2))
for r in runs:
    d, st = r["curve"]
    ax.plot(d * 1e3, st / 1e3, lw=1, label=f"seed {r['seed']}: {r['bending_strength_Pa'] / 1e3:.1f} kPa")
if len(runs) > 1:
    x, y = mean_curve([r["curve"] for r in runs])
    ax.plot(x * 1e3, y / 1e3, "k--", lw=1.5, label="pointwise mean of the seeds' curves")
if measured is not None:
    ax.plot(measured[0] * 1e3, measured[1] / 1e3, color="tab:red", lw=2, label="measured curve")
if s["measured_strength_Pa"] is not None:
    ax.axhline(s["measured_strength_Pa"] / 1e3, color="tab:red", ls=":",
               label=f"measured peak {s['measured_strength_Pa'] / 1e3:.1f} kPa")
if s["paper_simulated_strength_Pa"] is not None:
    ax.axhline(s["paper_simulated_strength_Pa"] / 1e3, color="tab:green", ls="-.",
               label=f"paper simulated {s['paper_simulated_strength_Pa'] / 1e3:.1f} kPa")
ax.set_xlabel("pin displacement (mm)")
ax.set_ylabel("bending stress (kPa)")
ax.set_ylim(bottom=0)
ax.legend(fontsize=7, loc="lower right")
ax.set_title(f"Three-point bending at the calibrated parameters ({p.profile}): mean strength "
             f"{s['mean_strength_Pa'] / 1e3:.1f} kPa over {s['n_repeats']} seeds", fontsize=9)
fig.tight_layout()
fig.savefig(smk.output.curves, dpi=130)
plt.close(fig)

# one broken mat per seed, stacked (each picture is a wide side view)
cols = 1 if len(runs) < 4 else 2
rows = math.ceil(len(runs) / cols)
fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 2.9 * rows), squeeze=False)
for ax in axes.flat:
    ax.axis("off")
for ax, mat in zip(axes.flat, smk.input.mats):
    ax.imshow(plt.imread(mat))
fig.tight_layout()
fig.savefig(smk.output.mats, dpi=110)
print(json.dumps(s, indent=2))
