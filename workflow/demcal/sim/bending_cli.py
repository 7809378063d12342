"""`demcal bending`: press a substrate mat in YADE, eject it and break it in 3-point bending.

The workflow's rules call exactly this code path (`run_bending`). Writes DIR/result.json (strength,
compression facts, comparison with the measurement, resolved parameters), DIR/bending.csv
(displacement_m, stress_Pa, ...), DIR/compression.csv (time_s, displacement_m, force_N, phase),
DIR/mat.png (side view of the broken mat: bonds intact / broken) and DIR/yade/ (params.json,
particles.csv, bonds.csv, log.txt).
"""
from __future__ import annotations

import copy
import shutil
import time
from pathlib import Path

from demcal.files import write_json_atomic
from demcal.paths import from_root
from demcal.sim.bending_params import bending_params
from demcal.sim.options import add_run_selection, simulate_selected
from demcal.sim.yade_runner import run_script


def add_arguments(p):
    add_run_selection(p)
    p.add_argument("--bond-factor", type=float, default=None,
                   help="override bending_test.bonds.bond_factor (bond strength multiplier)")
    p.add_argument("--measured-curve", default=None,
                   help="CSV (displacement_m, stress_Pa) to compare with; default bending_test.measured_curve_csv")


def run_bending(cfg: dict, profile: str, seed: int, levels: dict, out: Path,
                measured_curve: str | None = None, bond_factor: float | None = None) -> dict:
    from demcal.bending.compare import compare_curves, compare_peak, read_curve
    from demcal.bending.figures import render_mat
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    final = out / "result.json"
    for name in ("result.json", "bending.csv", "compression.csv", "mat.png"):
        (out / name).unlink(missing_ok=True)  # a failed rerun must not leave the old run's files looking current
    if bond_factor is not None:
        cfg = copy.deepcopy(cfg)
        cfg["bending_test"]["bonds"]["bond_factor"] = float(bond_factor)
    params = bending_params(cfg, profile, seed, levels)
    t0 = time.time()
    sim = run_script("bending.py", params, out / "yade")
    for name in ("bending.csv", "compression.csv"):
        shutil.copyfile(out / "yade" / name, out / name)
    render_mat(out / "yade" / "particles.csv", out / "yade" / "bonds.csv", out / "mat.png",
               title=f"{profile} seed {seed}: strength {sim['bending_strength_Pa']:.0f} Pa")
    bt = cfg["bending_test"]
    comparison = {}
    if bt.get("measured_strength_Pa") is not None:
        comparison["peak"] = compare_peak(sim["bending_strength_Pa"], bt["measured_strength_Pa"]).to_dict()
    curve_path = measured_curve or bt.get("measured_curve_csv")
    if curve_path:
        cp = from_root(curve_path)  # relative: to the working directory, else to the repository
        ds, ss = read_curve(out / "bending.csv")
        dm, sm = read_curve(cp)
        comparison["curve"] = compare_curves(ds, ss, dm, sm).to_dict()
    result = {
        "bending_strength_Pa": sim["bending_strength_Pa"],
        "peak_displacement_m": sim["peak_displacement_m"],
        "max_compression_force_N": sim["max_compression_force_N"],
        "springback_m": sim["springback_m"],
        "wall_time_s": time.time() - t0,
        "yade_wall_time_s": sim["wall_time_s"],
        "failure_detected": sim["failure_detected"],
        "largest_cluster_fraction_after_ejection": sim["largest_cluster_fraction_after_ejection"],
        "ejection_dimension_change": sim["ejection_dimension_change"],
        "measured_strength_Pa": bt.get("measured_strength_Pa"),
        "comparison": comparison,
        "seed": seed,
        "profile": profile,
        "factor_levels": params["factor_levels"],
        "parameters": params,
        "simulation": sim,
    }
    write_json_atomic(final, result)
    return result


def run(args) -> int:
    res = simulate_selected(args, "bending", run_bending, measured_curve=args.measured_curve,
                            bond_factor=args.bond_factor)
    if res is None:
        return 3
    peak = res["comparison"].get("peak", {})
    extra = f", {peak['peak_error'] * 100:+.1f} % vs measured" if peak else ""
    print(f"bending strength {res['bending_strength_Pa']:.0f} Pa at {res['peak_displacement_m'] * 1e3:.2f} mm"
          f"{extra}; compression {res['max_compression_force_N']:.4g} N, springback "
          f"{res['springback_m'] * 1e3:.3f} mm, {res['wall_time_s']:.1f} s")
    return 0
