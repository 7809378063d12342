"""`demcal repose`: one cylinder-lifting run in YADE, then both angle measurements.

The workflow's simulation rules call exactly this code path (`run_repose`).
Writes DIR/result.json (angles, run facts, resolved parameters), DIR/pile.png (rendered front
view with the fitted flank lines), and DIR/yade/ (params.json, particles.csv, log.txt).
"""
from __future__ import annotations

import time
from pathlib import Path

from demcal.errors import UserError
from demcal.files import write_json_atomic
from demcal.sim.options import add_run_selection, simulate_selected
from demcal.sim.repose_params import repose_params
from demcal.sim.yade_runner import run_script

DEFAULT_VIEWS = (0.0, 45.0, 90.0, 135.0)
SECTION_DIAMETERS = 3.0  # slab thickness of the cross-section angle, in median particle diameters


def add_arguments(p):
    add_run_selection(p)


def measure_pile(particles_csv: Path, out_png: Path, *, image_required: bool = True) -> dict:
    """Geometric angle (azimuthal planes) and image angle (rendered front views) of a pile.
    With image_required False a pile whose front views cannot be measured (material lifted with
    the cylinder wall stands as a shell: no descending flank) keeps its geometric angle and gets
    image angles of None with the reason; the study's measure decides which one must exist."""
    from demcal.imaging.pile_image import annotate, write_png
    from demcal.imaging.render import measure_front_views
    from demcal.measure.particles import load_particles
    from demcal.measure.pile_geometry import geometric_angle

    df = load_particles(particles_csv)
    geo = geometric_angle(df)  # outline of the whole pile per plane: what a camera sees
    # a 3-diameter slab through each plane: the cross-section, flatter on small ragged piles
    try:
        section = geometric_angle(df, depth_m=SECTION_DIAMETERS * 2.0 * float(df["radius"].median()))
        section_angle, section_detail = section.angle_deg, section.to_dict()
    except UserError as exc:  # a diagnostic only: it may fail where the outline does not
        section_angle, section_detail = None, {"error": str(exc)}
    pixel = float(df["radius"].median()) / 5.0
    try:
        views, images = measure_front_views(df, pixel_size_m=pixel, azimuths_deg=DEFAULT_VIEWS)
        write_png(out_png, annotate(images[0], views.views[0]))
        image = {"angle_image_deg": views.angle_deg, "angle_image_left_deg": views.angle_left_deg,
                 "angle_image_right_deg": views.angle_right_deg, "angle_image_spread_deg": views.spread_deg}
        image_detail = views.to_dict()
    except UserError as exc:
        if image_required:
            raise
        from demcal.imaging.render import render_front_view
        write_png(out_png, render_front_view(df, pixel_size_m=pixel, azimuth_deg=0.0))
        image = dict.fromkeys(("angle_image_deg", "angle_image_left_deg", "angle_image_right_deg",
                               "angle_image_spread_deg"))
        image_detail = {"error": str(exc)}
    return {
        "angle_deg": geo.angle_deg,
        "angle_left_deg": geo.angle_left_deg,
        "angle_right_deg": geo.angle_right_deg,
        "angle_spread_deg": geo.spread_deg,
        "angle_section_deg": section_angle,
        **image,
        "geometric": geo.to_dict(),
        "section": section_detail,
        "image": image_detail,
    }


def run_repose(cfg: dict, profile: str, seed: int, levels: dict, out: Path) -> dict:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    final = out / "result.json"
    if final.exists():
        final.unlink()  # a failed rerun must not leave the old result looking current
    params = repose_params(cfg, profile, seed, levels)
    t0 = time.time()
    sim = run_script("repose.py", params, out / "yade")
    # only the study's own measure must exist: the other one is a diagnostic
    angles = measure_pile(out / "yade" / "particles.csv", out / "pile.png",
                          image_required=cfg.get("study", {}).get("measure", "angle_deg") == "angle_image_deg")
    result = {
        **{k: v for k, v in angles.items() if k not in ("geometric", "section", "image")},
        "n_particles": sim["n_particles"],
        "n_spheres": sim["n_spheres"],
        "simulated_time_s": sim["simulated_time_s"],
        "wall_time_s": time.time() - t0,
        "yade_wall_time_s": sim["wall_time_s"],
        "seed": seed,
        "profile": profile,
        "factor_levels": params["factor_levels"],
        "parameters": params,
        "simulation": sim,
        "measurement": {k: angles[k] for k in ("geometric", "section", "image")},
    }
    write_json_atomic(final, result)
    return result


def run(args) -> int:
    res = simulate_selected(args, "repose", run_repose)
    if res is None:
        return 3
    image = f"{res['angle_image_deg']:.2f}" if res["angle_image_deg"] is not None else "not measured"
    print(f"angle {res['angle_deg']:.2f} deg (image {image}; left "
          f"{res['angle_left_deg']:.2f}, right {res['angle_right_deg']:.2f}), "
          f"{res['n_particles']} particles, {res['wall_time_s']:.1f} s")
    return 0
