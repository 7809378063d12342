"""Would cheap runs at the same seeds make the expensive verification cheaper? (issue 17, a control
variate). Reads paired repose runs of one setting at two fidelities (the same seeds, so the same
settled packing: only the lift differs) and prints the correlation of their angles with its 95 %
interval, and what a control variate would save with it.

    .venv/bin/python benchmarks/control_variate.py --runs results/convergence/tiny \
        --cheap base --expensive lift_speed_factor_2 [--measure angle_deg]

The runs are those of the convergence study (`snakemake convergence`, results/convergence/PROFILE/
VARIANT/SEED/result.json); any two variant folders with common seeds will do.

What it estimates. The refine stage verifies a setting by the mean of n expensive seeds. With m
cheap runs of the same setting (m >= n, the first n at the expensive runs' seeds) the control-variate
mean  ybar_e - b (ybar_c,n - ybar_c,m)  has variance  sd_e^2 / n * (1 - rho^2 (1 - n/m)),  so the
expensive seeds the same interval needs shrink by the factor 1 - rho^2 (1 - n/m): at most 1 - rho^2,
when cheap runs are free. This prints that factor at m = n (no saving), 4 n and m -> infinity, and
the rho the issue's multi-fidelity target needs (expensive seeds cut to 40 %: rho >= 0.77).
Printing only: no threshold is asserted.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy import stats


def read(folder: Path, measure: str) -> dict[int, float]:
    out = {}
    for f in sorted(folder.glob("*/result.json")):
        d = json.loads(f.read_text())
        out[int(d["seed"])] = float(d[measure])
    return out


def fisher_interval(r: float, n: int, level: float = 0.95) -> tuple[float, float]:
    if n <= 3:
        return (-1.0, 1.0)
    z, half = np.arctanh(np.clip(r, -0.999999, 0.999999)), stats.norm.ppf(0.5 + level / 2) / np.sqrt(n - 3)
    return float(np.tanh(z - half)), float(np.tanh(z + half))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", required=True, help="folder of variant folders (results/convergence/PROFILE)")
    ap.add_argument("--cheap", default="base")
    ap.add_argument("--expensive", default="lift_speed_factor_2")
    ap.add_argument("--measure", default="angle_deg", choices=["angle_deg", "angle_image_deg"])
    a = ap.parse_args(argv)
    runs = Path(a.runs)
    cheap, dear = read(runs / a.cheap, a.measure), read(runs / a.expensive, a.measure)
    seeds = sorted(set(cheap) & set(dear))
    if len(seeds) < 3:
        sys.exit(f"control_variate: {len(seeds)} common seeds in {runs / a.cheap} and {runs / a.expensive}; "
                 "need at least 3 (run both variants at the same seeds)")
    c, e = np.array([cheap[s] for s in seeds]), np.array([dear[s] for s in seeds])
    n = len(seeds)
    r = float(np.corrcoef(c, e)[0, 1])
    lo, hi = fisher_interval(r, n)
    rs = stats.spearmanr(c, e)
    d = e - c
    print(f"paired runs: {n} seeds ({seeds[0]}-{seeds[-1]}), measure {a.measure}")
    print(f"{'seed':>6} {a.cheap:>10} {a.expensive:>10}")
    for s, x, y in zip(seeds, c, e):
        print(f"{s:>6} {x:10.2f} {y:10.2f}")
    print(f"cheap ({a.cheap}): mean {c.mean():.2f} deg, sd {c.std(ddof=1):.2f}")
    print(f"expensive ({a.expensive}): mean {e.mean():.2f} deg, sd {e.std(ddof=1):.2f}")
    print(f"shift expensive - cheap: {d.mean():+.2f} deg, se {d.std(ddof=1) / np.sqrt(n):.2f}")
    print(f"Pearson rho {r:.3f}, 95 % interval (Fisher z) [{lo:.3f}, {hi:.3f}]; Spearman {rs.statistic:.3f} "
          f"(p {rs.pvalue:.3f})")
    loo = [float(np.corrcoef(np.delete(c, i), np.delete(e, i))[0, 1]) for i in range(n)]
    print(f"leaving one seed out: rho {min(loo):.3f} (without seed {seeds[int(np.argmin(loo))]}) to {max(loo):.3f} "
          f"(without seed {seeds[int(np.argmax(loo))]})")
    print("expensive seeds a control variate needs, as a fraction of plain averaging (rho at its estimate "
          "and its interval ends):")
    r2_lo = 0.0 if lo < 0 < hi else min(lo * lo, hi * hi)  # rho^2 over the interval of rho
    r2_hi = max(lo * lo, hi * hi)
    for label, ratio in (("m = n", 1.0), ("m = 4 n", 4.0), ("m -> inf", np.inf)):
        keep = 1 - 1 / ratio
        print(f"  {label:>9}: {1 - r * r * keep:.2f}  (interval {1 - r2_hi * keep:.2f}-{1 - r2_lo * keep:.2f})")
    print("rho for 40 % of the expensive seeds (free cheap runs): 0.775")
    return 0


if __name__ == "__main__":
    sys.exit(main())
