"""Are the pile segments' tests calibrated, and does the diagnosis' own seed set sit where the
model's piles do? Measured on piles of ONE model at ONE setting (no simulation here):

* the diagnosis cache's baseline piles (seeds 101, 102, ... at the calibrated levels) and
* the null twins' recorded piles' runs (the same model, config and levels, twin seeds 20000+),

all rendered at the twins' camera scale. Two prints:

1. per segment, the diagnosis seed set against the null twins' piles (mean, Welch t): a shared
   draw that every benchmark case is compared with shows here, not in any one case;
2. exchange: random splits of the pooled piles into n_sim "simulated" and n_rec "recorded", every
   pile segment tested as a diagnosis tests it (demcal.diagnose.locate, Holm over the pile's
   segments): the share of splits with p < 0.05 and < 0.01 per segment, and the share with any
   pile segment flagged, for each band cut (`cut_on`: 'all', the rule, and 'simulated', the rule
   before 2026-12-22). Under exchange a calibrated test gives its nominal rate.

    PYTHONPATH=workflow .venv/bin/python benchmarks/pile_band_exchange.py \\
        [--bench results/benchmarks/diagnosis_twins] [--splits 2000] [--sizes 6x5 3x5]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from demcal.diagnose.locate import RESIDUAL, locate
from demcal.diagnose.pile import pile_segments
from demcal.diagnose.simulated import profile_of_particles
from demcal.measure.particles import load_particles

NULLS = ("null-1", "null-2", "null-3")
BASELINE = "cache/runs/repose/off-043d53612e46/repose"  # the benchmark's baseline key (tiny, 2026-12-16 levels)


def _profiles(runs: list[str], px: float):
    return [profile_of_particles(load_particles(Path(r) / "yade" / "particles.csv"), px) for r in runs]


def _angle(run: str) -> float:
    return json.loads((Path(run) / "result.json").read_text())["angle_deg"]


def _pile_p(sim, rec, cut_on: str) -> dict[str, tuple[float, float]]:
    rows = locate(pile_segments(sim, rec, cut_on=cut_on))
    return {r["segment"]: (r["p_value"], r["p_adjusted"]) for r in rows if r["test_kind"] == RESIDUAL}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", type=Path, default=Path("results/benchmarks/diagnosis_twins"))
    ap.add_argument("--splits", type=int, default=2000)
    ap.add_argument("--sizes", nargs="+", default=["6x5", "3x5"], help="n_sim x n_rec of each split")
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    diag = sorted((a.bench / BASELINE).glob("seed_*"), key=lambda p: int(p.name[5:]))
    # the shared seed set of the benchmark's diagnoses (101, 102, ...); other bases in that folder
    # (a case diagnosed with its own --seed-base) are other draws
    diag = [str(p) for p in diag if (p / "result.json").is_file() and int(p.name[5:]) < 1000]
    twins = {c: json.loads((a.bench / "truth" / f"{c}.json").read_text()) for c in NULLS}
    px = twins[NULLS[0]]["camera"]["mm_per_px"] * 1e-3
    twin_runs = [r for c in NULLS for r in twins[c]["runs"]["piles"]]
    print(f"{len(diag)} diagnosis seeds ({Path(diag[0]).name}..{Path(diag[-1]).name}), "
          f"{len(twin_runs)} null-twin piles ({', '.join(NULLS)}), rendered at {px * 1e3:.3g} mm/px")
    print("angles (deg): diagnosis " + " ".join(f"{_angle(r):.1f}" for r in diag)
          + f" (mean {np.mean([_angle(r) for r in diag]):.2f}); twins mean {np.mean([_angle(r) for r in twin_runs]):.2f}")
    pd_, pt = _profiles(diag, px), _profiles(twin_runs, px)

    print("\n1. the diagnosis seed set against the null twins' piles (cut on all profiles)")
    rows = locate(pile_segments(pd_, pt, cut_on="all"))
    print(f"{'segment':28s} {'diagnosis':>10s} {'twins':>10s} {'t':>6s} {'df':>5s} {'p':>8s}")
    for r in rows:
        if r["test_kind"] == RESIDUAL:
            print(f"{r['segment']:28s} {r['sim_mean']:10.4g} {r['rec_mean']:10.4g} {r['statistic']:6.2f} "
                  f"{r['df']:5.1f} {r['p_value']:8.2g}")
    for n in range(3, len(diag) + 1, 3):
        rows = locate(pile_segments(pd_[:n], pt, cut_on="all"))
        worst = min((r for r in rows if r["test_kind"] == RESIDUAL), key=lambda r: r["p_value"])
        print(f"  first {n} seeds: largest gap {worst['segment']} t {worst['statistic']:.2f} (p {worst['p_value']:.2g})")

    pool = pd_ + pt
    rng = np.random.default_rng(a.seed)
    for size in a.sizes:
        ns, nr = (int(x) for x in size.split("x"))
        print(f"\n2. exchange: {a.splits} random splits of the {len(pool)} piles into {ns} simulated x {nr} recorded")
        for cut in ("all", "simulated"):
            hits5, hits1, any_flag = {}, {}, 0
            for _ in range(a.splits):
                idx = rng.permutation(len(pool))
                p = _pile_p([pool[i] for i in idx[:ns]], [pool[i] for i in idx[ns:ns + nr]], cut)
                for seg, (raw, adj) in p.items():
                    hits5[seg] = hits5.get(seg, 0) + (raw < 0.05)
                    hits1[seg] = hits1.get(seg, 0) + (raw < 0.01)
                any_flag += any(adj < 0.05 for _, adj in p.values())
            print(f"  cut_on={cut!r}: any pile segment flagged (Holm over the pile's {len(hits5)}, alpha 0.05) "
                  f"in {any_flag / a.splits:.1%}")
            for seg in hits5:
                print(f"    {seg:28s} p<0.05 {hits5[seg] / a.splits:6.1%}   p<0.01 {hits1[seg] / a.splits:6.2%}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
