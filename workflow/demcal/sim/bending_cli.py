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

from demcal.config import load_config
from demcal.results_io import write_json_atomic
from demcal.sim.params import bending_params, parse_set_options
from demcal.sim.run_arguments import add_run_selection
from demcal.sim.yade_runner import SimulationError, run_script

ROOT = Path(__file__).resolve().parents[3]


def add_arguments(p):
    add_run_selection(p)
    p.add_argument("--bond-factor", type=float, default=None,
                   help="override bending_test.bonds.bond_factor (bond strength multiplier)")
    p.add_argument("--measured-curve", default=None,
                   help="CSV (displacement_m, stress_Pa) to compare with; default bending_test.measured_curve_csv")
    p.add_argument("--out", required=True, help="output folder")


def render_mat(particles_csv: Path, bonds_csv: Path, out_png: Path, title=""):
    """Side view (x-z) of the mat: particles as discs, intact bonds grey, broken bonds red."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    p = pd.read_csv(particles_csv)
    b = pd.read_csv(bonds_csv)
    broken_ids = set(b.loc[b.intact == 0, "id1"]) | set(b.loc[b.intact == 0, "id2"])
    fig, ax = plt.subplots(figsize=(8, 3.2))
    order = p.sort_values("y")
    discs = [Circle((r.x * 1e3, r.z * 1e3), r.radius * 1e3) for r in order.itertuples()]
    colours = ["#e8a07a" if i in broken_ids else "#b9b9b9" for i in order.id]
    ax.add_collection(PatchCollection(discs, facecolor=colours, edgecolor="#555555", linewidth=0.3, alpha=0.8))
    for flag, colour, lw in ((1, "#2b6f2b", 0.5), (0, "#d00000", 1.2)):
        sel = b[b.intact == flag]
        segs = [((r.x1 * 1e3, r.z1 * 1e3), (r.x2 * 1e3, r.z2 * 1e3)) for r in sel.itertuples()]
        ax.add_collection(LineCollection(segs, colors=colour, linewidths=lw,
                                         label=f"{'intact' if flag else 'broken'} bonds ({len(sel)})"))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("z (mm)")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=130)
    plt.close(fig)


def run_bending(cfg: dict, profile: str, seed: int, levels: dict, out: Path,
                measured_curve: str | None = None, bond_factor: float | None = None) -> dict:
    from demcal.bending_compare import compare_curves, compare_peak, read_curve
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
        cp = Path(curve_path)
        if not cp.is_absolute() and not cp.exists():
            cp = ROOT / cp  # relative: to the working directory, else to the repository (as the workflow)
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
    cfg = load_config(args.config)
    levels = parse_set_options(args.set)
    try:
        res = run_bending(cfg, args.profile, args.seed, levels, Path(args.out),
                          measured_curve=args.measured_curve, bond_factor=args.bond_factor)
    except SimulationError as exc:
        print(f"demcal bending: simulation failed: {exc}")
        return 3
    peak = res["comparison"].get("peak", {})
    extra = f", {peak['peak_error'] * 100:+.1f} % vs measured" if peak else ""
    print(f"bending strength {res['bending_strength_Pa']:.0f} Pa at {res['peak_displacement_m'] * 1e3:.2f} mm"
          f"{extra}; compression {res['max_compression_force_N']:.4g} N, springback "
          f"{res['springback_m'] * 1e3:.3f} mm, {res['wall_time_s']:.1f} s")
    return 0
