"""Rule 5 of the diagnosis (demcal.diagnose.settle) on the synthetic family of
tests/diagnose/test_settle.py: how many first verdicts are right, wrong or a tie, and what
re-measuring a tie's noisiest signature at twice the seeds makes of the ties. Pure statistics,
printing, never asserting (the test asserts on draws 0-119).

    PYTHONPATH=workflow .venv/bin/python benchmarks/settle_family.py --draws 120 320
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from demcal.diagnose.decide import NAMED, TIE  # noqa: E402
from demcal.diagnose.settle import settle_ties  # noqa: E402
from tests.diagnose.test_decide_draws import TRUE  # noqa: E402
from tests.diagnose.test_settle import family, kind_of  # noqa: E402


def label(d) -> str:
    if d.verdict == NAMED:
        return "right" if d.mechanism == TRUE else "wrong"
    return "tie" if d.verdict == TIE else "other"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", nargs=2, type=int, default=[0, 120], metavar=("FROM", "TO"))
    a = ap.parse_args(argv)
    before, after, moves = {}, {}, {}
    for draw in range(*a.draws):
        dec, measured, sse, measure, again = family(draw)
        new, *_, rounds, _ = settle_ties(dec, measured, sse, kind_of=kind_of, measure=measure,
                                         decide_again=again, log=lambda s: None)
        before[label(dec)] = before.get(label(dec), 0) + 1
        after[label(new)] = after.get(label(new), 0) + 1
        if rounds:
            k = f"{label(dec)} -> {label(new)}"
            moves[k] = moves.get(k, 0) + 1
    print(f"draws {a.draws[0]}-{a.draws[1] - 1}")
    print("before rule 5:", dict(sorted(before.items())))
    print("after rule 5: ", dict(sorted(after.items())))
    print("re-measured:  ", dict(sorted(moves.items())))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
