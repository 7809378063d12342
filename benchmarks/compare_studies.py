"""Compare two finished study folders run by the same config: every simulated result.json must
be identical apart from timing keys, every per-run output file byte-identical. The check behind a
refactor that claims "behaviour unchanged" (docs/measurements/2026-12-15-layout-behaviour-unchanged.md).

    .venv/bin/python benchmarks/compare_studies.py OLD_DIR NEW_DIR

Prints one line per run and a closing tally; keys present only in the new result.json are listed
(e.g. a numeric the YADE script used to default silently, now explicit in params.json).
Exit 1 when anything differs. Prints; asserts nothing about speed.
"""
from __future__ import annotations

import filecmp
import json
import sys
from pathlib import Path

TIMING = ("wall_time",)        # wall_time_s, yade_wall_time_s, simulation.wall_time_s
RUN_FILES = ("pile.png", "bending.csv", "compression.csv", "mat.png", "yade/particles.csv", "yade/bonds.csv",
             "yade/bending.csv", "yade/compression.csv")


def flat(d, prefix=""):
    if not isinstance(d, dict):
        return {prefix[:-1]: d}
    out = {}
    for k, v in d.items():
        out.update(flat(v, f"{prefix}{k}."))
    return out


def compare_result(old: Path, new: Path) -> tuple[list[str], list[str]]:
    fa, fb = flat(json.loads(old.read_text())), flat(json.loads(new.read_text()))
    diffs, added = [], []
    for k in sorted(set(fa) | set(fb)):
        if any(t in k for t in TIMING):
            continue
        if k not in fa:
            added.append(f"{k}={fb[k]}")
        elif k not in fb:
            diffs.append(f"only in old: {k}")
        elif fa[k] != fb[k]:
            diffs.append(f"{k}: {fa[k]!r} -> {fb[k]!r}")
    return diffs, added


def main(old_root: Path, new_root: Path) -> int:
    runs = sorted(p.relative_to(old_root / "results") for p in (old_root / "results").glob("*/runs/*/result.json"))
    bad, added_keys = 0, set()
    for rel in runs:
        old, new = old_root / "results" / rel, new_root / "results" / rel
        if not new.is_file():
            print(f"{rel.parent}: MISSING in new")
            bad += 1
            continue
        diffs, added = compare_result(old, new)
        files = [f for f in RUN_FILES if (old.parent / f).is_file()]
        differ = [f for f in files if not filecmp.cmp(old.parent / f, new.parent / f, shallow=False)]
        added_keys.update(a.split("=")[0] for a in added)
        status = "identical" if not diffs and not differ else "DIFFERENT"
        bad += status != "identical"
        print(f"{str(rel.parent):28s} {status}; {len(files)} files byte-identical"
              + (f"; differ: {differ}" if differ else "") + (f"; {diffs[:5]}" if diffs else ""))
    print(f"\n{len(runs) - bad} of {len(runs)} runs identical apart from timing keys")
    if added_keys:
        print("keys only in the new result.json (every run): " + ", ".join(sorted(added_keys)))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1]), Path(sys.argv[2])))
