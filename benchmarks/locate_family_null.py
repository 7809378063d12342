"""How often pure noise flags anything, with the correction over every test (the rule until
2026-12-24) and over Tarone's family (the tests that can reach significance; the rule since).

Synthetic recordings of all three tests at once (tests/diagnose/synthetic.py: piles, compression
and bending curves with smooth seed noise), simulated and recorded sides drawn from the same model,
located as a diagnosis locates them. Prints, per design (simulated seeds x recorded replicates), the
family size under each rule and the share of draws with any flag (nominal: at most alpha), with its
95 % binomial interval. No YADE; numbers, not assertions (tests/diagnose/test_locate.py asserts).

    PYTHONPATH=workflow:. .venv/bin/python benchmarks/locate_family_null.py [--draws 1000] [--sizes 3x3 6x3 6x5]
"""
from __future__ import annotations

import argparse

import numpy as np
from scipy import stats
from statsmodels.stats.multitest import multipletests

from demcal.diagnose.bending import bending_segments
from demcal.diagnose.compression import compression_segments
from demcal.diagnose.locate import locate
from demcal.diagnose.pile import pile_segments
from tests.diagnose import synthetic as syn


def draw(rng, m: int, k: int):
    segs = []
    for make, cut in ((syn.profile, pile_segments), (syn.compression, compression_segments),
                      (syn.bending, bending_segments)):
        segs += cut([make(rng) for _ in range(m)], [make(rng) for _ in range(k)])
    return locate(segs)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=1000)
    ap.add_argument("--sizes", nargs="+", default=["3x3", "6x3", "6x5"])
    ap.add_argument("--alpha", type=float, default=0.05)
    ap.add_argument("--seed", type=int, default=20261224)
    a = ap.parse_args(argv)
    print(f"pure noise, {a.draws} draws per design, alpha {a.alpha}, seed {a.seed}")
    print(f"{'design':>8} {'tests':>6} {'family':>7} {'any flag, all tests':>26} {'any flag, Tarone family':>26}")
    for size in a.sizes:
        m, k = (int(x) for x in size.split("x"))
        rng = np.random.default_rng(a.seed)
        old = new = 0
        n_all, n_fam = [], []
        for _ in range(a.draws):
            rows = draw(rng, m, k)
            p = np.array([r["p_value"] for r in rows], float)
            ok = np.isfinite(p)
            old += bool(multipletests(p[ok], alpha=a.alpha, method="holm")[0].any())
            new += any(r["flagged"] for r in rows)
            n_all.append(int(ok.sum()))
            n_fam.append(sum(r["in_family"] for r in rows))

        def share(x):
            lo, hi = stats.beta.ppf([0.025, 0.975], [x, x + 1], [a.draws - x + 1, a.draws - x])
            return f"{x / a.draws:6.3f} [{np.nan_to_num(lo):.3f}, {hi:.3f}]"
        print(f"{size:>8} {np.median(n_all):6.0f} {np.median(n_fam):7.0f} {share(old):>26} {share(new):>26}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
