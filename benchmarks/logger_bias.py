"""The logger's bias on the kept twins (docs/diagnosis.md, "The simulation seen through the
recordings' logger"): for every kept own-seed diagnosis, the compression and bending segments of
its recordings against its cached baseline runs, with the simulated curves as YADE wrote them and
as the recordings' logger would have sampled them (demcal.diagnose.logger; `locate` and
`diagnose` with demcal.diagnose.build.AS_LOGGED on). No simulation, seconds; printing, never asserting. Needs the
shared run cache unpacked (any run of benchmarks/diagnosis_twins.py does that).

    PYTHONPATH=workflow .venv/bin/python benchmarks/logger_bias.py [--draw diagnosis-own]
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from locate_kept_diagnoses import CACHE, KEPT, baseline_folders  # noqa: E402

from demcal.diagnose.bending import bending_segments  # noqa: E402
from demcal.diagnose.compression import compression_segments  # noqa: E402
from demcal.diagnose.logger import bending_as_logged, compression_as_logged  # noqa: E402
from demcal.diagnose.noise import standardised_residual  # noqa: E402
from demcal.diagnose.simulated import load_bending_run  # noqa: E402
from demcal.recordings.load import load_recordings  # noqa: E402

SEGMENTS = ("peak force", "springback", "force decay during the hold", "loading slope", "peak")


def statistics(segments) -> dict[str, float]:
    out = {}
    for s in segments:
        if s.name in SEGMENTS and np.isfinite(s.sim).all() and np.isfinite(s.rec).all():
            out[f"{s.test}: {s.name}"] = standardised_residual(s.sim, s.rec, sim_step=s.sim_step,
                                                               rec_step=s.rec_step).statistic
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draw", default="diagnosis-own", help="which kept diagnosis of each case (its runs)")
    a = ap.parse_args(argv)
    table: dict[str, dict[str, tuple[float, float]]] = {}
    for case in sorted(KEPT.iterdir()):
        path = case / a.draw / "diagnosis.json"
        if not path.is_file():
            continue
        folders = baseline_folders(json.loads(path.read_text()))["bending"]
        if not folders or not all(p.is_dir() for p in folders):
            print(f"{case.name}: its bending runs are not in {CACHE}", file=sys.stderr)
            continue
        rec = load_recordings(case / "recordings")
        runs = [load_bending_run(f) for f in folders]
        sim_c, sim_b = [r.compression for r in runs], [r.bending for r in runs]
        written = statistics(compression_segments(sim_c, rec.compression_curves)
                             + bending_segments(sim_b, rec.bending_curves))
        logged = statistics(compression_segments(compression_as_logged(sim_c, rec.compression_curves),
                                                 rec.compression_curves)
                            + bending_segments(bending_as_logged(sim_b, rec.bending_curves), rec.bending_curves))
        table[case.name] = {k: (written[k], logged.get(k, np.nan)) for k in written}
    rows = sorted({k for v in table.values() for k in v})
    print("standardised residual (recorded - simulated) / se; each cell: as written -> through the logger\n")
    print("| case | " + " | ".join(rows) + " |")
    print("|---|" + "---:|" * len(rows))
    for case, v in table.items():
        print(f"| {case} | " + " | ".join(f"{v[k][0]:+.1f} -> {v[k][1]:+.1f}" if k in v else "-" for k in rows) + " |")
    for k in rows:
        w = np.array([v[k][0] for v in table.values() if k in v])
        g = np.array([v[k][1] for v in table.values() if k in v])
        nulls = [v[k] for c, v in table.items() if c.startswith("null") and k in v]
        print(f"- {k}: mean over {w.size} cases {w.mean():+.2f} -> {g.mean():+.2f}; "
              f"null twins {', '.join(f'{x:+.1f}' for x, _ in nulls)} -> {', '.join(f'{y:+.1f}' for _, y in nulls)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
