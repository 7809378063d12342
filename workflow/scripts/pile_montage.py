# Every run's pile image (front view with its fitted flank lines) on one sheet, labelled.
import sys; sys.path.insert(0, __import__("os").path.dirname(__file__))  # noqa: E702
import math
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from _log import to_log  # noqa: E402

smk = snakemake  # noqa: F821
to_log(smk)
detail = pd.read_csv(smk.input.detail)
stage_dir = Path(smk.input.detail).parent
key = "seed" if "run" not in detail else "run"
ids = [(f"{int(v):02d}" if key == "run" else str(int(v))) for v in detail[key]]
n = len(ids)
cols = min(6, n)
rows = math.ceil(n / cols)
fig, axes = plt.subplots(rows, cols, figsize=(2.6 * cols, 2.2 * rows), squeeze=False)
for ax in axes.flat:
    ax.axis("off")
for ax, rid, (_, r) in zip(axes.flat, ids, detail.iterrows()):
    ax.imshow(plt.imread(stage_dir / "runs" / rid / "pile.png"))
    ax.set_title(f"{key} {rid}: {r[smk.params.measure]:.1f} deg", fontsize=8)
fig.tight_layout()
fig.savefig(smk.output[0], dpi=110)
