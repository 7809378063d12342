"""Cylinder-lifting angle-of-repose test (run in Debian's python3 with libyade on PYTHONPATH).

    python3 repose.py PARAMS.json OUTDIR

PARAMS.json holds every parameter, already resolved to SI units and scaled for the fidelity
profile by the venv (`demcal.sim.repose_params`); nothing is defaulted here. Phases:
  1. fill: particles generated without overlaps in a loose column inside the steel cylinder
     (with the mechanism `agglomerates`: a share of the free spheres replaced by bonded lumps)
  2. settle: gravity packs them until the kinetic-energy ratio falls below the rest threshold
  3. lift: the cylinder rises at the lift speed until its lower rim clears the pile
  4. rest: run until the pile is at rest (kinetic-energy criterion), capped in simulated time
Writes OUTDIR/particles.csv (final state), OUTDIR/result.json (run facts), OUTDIR/log.txt;
with numerics.benchmark_steps also throughput.json and timed_state.json (the settled packing timed).
The angle itself is measured in the venv from particles.csv (geometry and rendered image).
A run that diverges, leaves the domain or never comes to rest exits 3 and writes no result.json.
"""
import math
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before yade loads OpenMP: idle threads spin otherwise
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from demcal_yade.io import main_guard, write_json_atomic, write_csv_atomic, SimulationFailed  # noqa: E402
from demcal_yade.scene import prepare, set_time_step  # noqa: E402
from demcal_yade.engines import standard_engines  # noqa: E402
from demcal_yade.loop import run_until  # noqa: E402
from demcal_yade.packing import Species, species_counts, fill_cylinder_to_volume  # noqa: E402
from demcal_yade.bodies import add_particles, sphere_rows, dynamic_bodies, PARTICLE_COLUMNS  # noqa: E402
from demcal_yade.watchdog import Watchdog  # noqa: E402
from demcal_yade.contact.agglomerates import lumped_counts, bond_lumps  # noqa: E402


def build_cylinder(radius, height, segments, material_id):
    from yade import O, geom
    facets = geom.facetCylinder((0, 0, height / 2), radius, height, segmentsNumber=int(segments),
                                wallMask=4, material=material_id)  # side wall only, open ends
    return O.bodies.append(facets)


def run(params, outdir, log):
    from yade import O, utils
    t_wall = time.time()
    rp, num = params["repose"], params["numerics"]
    g = float(params["gravity"])
    ids, model = prepare(params)
    names = {v: k for k, v in ids.items()}

    # 1. fill
    species = [Species.from_params(m, p) for m, p in sorted(params["particles"].items())]
    radius, fill_h = float(rp["cylinder_radius"]), float(rp["fill_height"])
    solid = math.pi * radius ** 2 * fill_h * float(rp["settled_solid_fraction"])
    mix = params["mix"]
    counts = species_counts(species, solid, mix["volume_ratio"], mix["basis"],
                            mix.get("packing_fraction"))
    lumps = model.mechanism("agglomerates")
    species, fill_counts = lumped_counts(lumps, params, species, counts)
    particles, column_top = fill_cylinder_to_volume(int(params["seed"]), species, fill_counts, radius, 0.0,
                                                    float(num["generation_solid_fraction"]))
    log(f"generated {len(particles)} particles {fill_counts} in a {column_top * 1e3:.1f} mm column")
    wall_id = ids[rp["wall_material"]]
    floor = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=wall_id))
    cyl_height = max(float(rp["cylinder_height"]), 1.05 * column_top)
    cylinder = build_cylinder(radius, cyl_height, rp["cylinder_segments"], wall_id)
    add_particles(particles, ids, num["clump_discretization"], lumps)
    watch = model.bodies_needing_update(O.bodies) + [floor] + list(cylinder)
    wd = Watchdog(g, domain_radius=float(num["domain_radius_factor"]) * radius,
                  domain_top=3 * column_top, blowup_factor=float(num["blowup_factor"]),
                  check_every=int(num["check_every"]))
    O.engines = standard_engines(model, gravity=(0, 0, -g),
                                 extra_after=model.engines(watch) + [wd.engine()])
    dt = set_time_step(num["dt_safety"])
    spheres = [b for b in O.bodies if b is not None and type(b.shape).__name__ == "Sphere"]
    d_mean = 2 * sum(b.shape.radius for b in spheres) / len(spheres)
    wd.calibrate(d_mean)
    bond_lumps(lumps, log)
    # at rest: at most rest_moving_fraction of the particles move faster than
    # rest_speed_fraction x sqrt(g d), the speed of a fall through a fraction of a diameter
    v_rest = float(num["rest_speed_fraction"]) * math.sqrt(g * d_mean)
    moving_max = float(num["rest_moving_fraction"])
    at_rest = lambda: wd.moving_fraction(v_rest) <= moving_max
    log(f"dt = {dt:.3e} s ({num['dt_safety']} x P-wave), {len(spheres)} spheres, "
        f"{len(dynamic_bodies())} particles")

    progress_every_s = float(num["progress_log_every_s"])

    def phase(name, condition, max_time, min_time=0.0, fail_if_capped=True):
        t0 = O.time
        next_report = [time.time() + progress_every_s]

        def finished():
            # a lab-speed lift runs for hours: say where the phase is, once a wall-clock interval
            if time.time() >= next_report[0]:
                next_report[0] += progress_every_s
                log(f"{name}: {O.time - t0:.3f} of at most {max_time:.3g} s simulated, "
                    f"{100 * wd.moving_fraction(v_rest):.1f} % moving")
            return wd.reason is not None or (O.time - t0 >= min_time and condition())
        ok = run_until(finished, max_steps=int(max_time / O.dt) + 1, check_every=wd.check_every)
        wd.raise_if_tripped()
        if not ok and fail_if_capped:
            raise SimulationFailed(
                f"never came to rest: {name} still moving after {max_time} s simulated "
                f"({100 * wd.moving_fraction(v_rest):.1f} % of particles faster than {v_rest:.3g} m/s, "
                f"allowed {100 * moving_max:.1f} %)")
        log(f"{name}: {O.time - t0:.3f} s simulated, {100 * wd.moving_fraction(v_rest):.1f} % moving, "
            f"kinetic ratio {wd.kinetic_ratio():.3g}")
        return O.time - t0

    # 2. settle
    t_settle = phase("settle", at_rest,
                     float(num["settle_max_time"]), min_time=float(num["settle_min_time"]))
    lumps_settled = lumps.summary() if lumps is not None else None   # what the pour left of them
    if "benchmark_steps" in num:   # benchmarks/repose_throughput.py: time engine variants here
        from demcal_yade.throughput import measure
        from demcal_yade.timed_state import write_timed_state
        # the state every variant starts from, for the LIGGGHTS comparison (benchmarks/)
        write_timed_state(os.path.join(outdir, "timed_state.json"), params, names, {
            "floor_z_m": 0.0, "wall_material": rp["wall_material"],
            "cylinder": {"radius_m": radius, "bottom_z_m": 0.0, "height_m": cyl_height,
                         "segments": int(rp["cylinder_segments"]), "lifted": False,
                         "vel_m_s": [float(c) for c in O.bodies[cylinder[0]].state.vel]},
        }, int(num["benchmark_steps"]))
        write_json_atomic(os.path.join(outdir, "throughput.json"),
                          measure(model, list(O.engines), int(num["benchmark_steps"]), (0, 0, -g)))
        log("throughput measured")
    # 3. lift: the rim must clear the top of the pile
    top = max(b.state.pos[2] + b.shape.radius for b in spheres)
    v_lift = float(rp["lift_speed"])
    for fid in cylinder:
        O.bodies[fid].state.vel = (0, 0, v_lift)
    z0 = O.bodies[cylinder[0]].state.pos[2]
    lift_dist = top + 2 * d_mean
    t_lift = phase("lift", lambda: O.bodies[cylinder[0]].state.pos[2] - z0 >= lift_dist,
                   1.5 * lift_dist / v_lift)
    for fid in cylinder:
        # out of the way: stop it, and stop it from touching the pile again
        O.bodies[fid].state.vel = (0, 0, 0)
    # 4. rest
    t_rest = phase("rest", at_rest, float(num["rest_max_time"]),
                   min_time=float(num["rest_min_time"]))

    rows = sphere_rows(model.material_names)   # lump twins are named as their material
    write_csv_atomic(os.path.join(outdir, "particles.csv"), PARTICLE_COLUMNS, rows)
    pile_top = max(r[3] + r[4] for r in rows)
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "test": "repose", "seed": int(params["seed"]),
        "n_particles": len(dynamic_bodies()), "n_spheres": len(rows), "counts": counts,
        "simulated_time_s": O.time, "settle_time_s": t_settle, "lift_time_s": t_lift,
        "rest_time_s": t_rest, "steps": O.iter, "dt_s": O.dt,
        "final_kinetic_ratio": wd.kinetic_ratio(), "pile_height_m": pile_top,
        "final_moving_fraction": wd.moving_fraction(v_rest), "rest_speed_m_s": v_rest,
        "wall_time_s": time.time() - t_wall,
        **({"agglomerates": {**lumps.summary(), "fill_counts": fill_counts,
                             "bonds_intact_after_settle": lumps_settled["bonds_intact"]}}
           if lumps is not None else {}),
    })
    log(f"done: {O.iter} steps, {O.time:.3f} s simulated, {time.time() - t_wall:.1f} s wall")


if __name__ == "__main__":
    main_guard(run)
