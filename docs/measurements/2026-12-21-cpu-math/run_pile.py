"""One baseline tiny pile (ROOT/config/config.yaml at the 2026-12-16 levels) at a seed; prints its angle.

    PYTHONPATH=ROOT/workflow .venv/bin/python run_pile.py ROOT SEED OUT_DIR
"""
import sys, json
from pathlib import Path
from demcal.config import load_config
from demcal.sim.options import levels_file
from demcal.sim.repose_cli import run_repose
root = Path(sys.argv[1]); seed = int(sys.argv[2]); out = Path(sys.argv[3])
cfg = load_config(str(root / "config/config.yaml"))
levels = levels_file(str(root / "docs/measurements/2026-12-16-locate/levels.json"))
r = run_repose(cfg, "tiny", seed, levels, out)
print(json.dumps({"seed": seed, "angle_deg": r["angle_deg"], "n_particles": r["n_particles"], "wall": r["wall_time_s"]}))
