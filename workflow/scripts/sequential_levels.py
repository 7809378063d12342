# The levels of one run of a sequential round, as the file the run reads (`--levels`).
import json
from pathlib import Path

from demcal.design.levels import run_level
from demcal.rule_log import to_log

smk = snakemake  # noqa: F821
to_log(smk)
d = json.loads(Path(smk.input.decision).read_text())
seed = int(smk.wildcards.seed)
fidelity = {"runs": "expensive", "cheap": "cheap"}[smk.wildcards.level]
fids = d.get("fidelity") or ["expensive"] * len(d.get("seeds", []))
if d["action"] != "simulate" or seed not in d["seeds"] or fids[d["seeds"].index(seed)] != fidelity:
    raise SystemExit(f"{smk.input.decision}: asks for no {fidelity} run with seed {seed}")
setting = d["settings"][d["seeds"].index(seed)]
levels = {n: run_level(v) for n, v in zip(d["factors"], setting)}
Path(smk.output[0]).write_text(json.dumps({"round": d["round"], "seed": seed, "fidelity": fidelity,
                                            "calibrated": levels}, indent=2))
print(levels)
