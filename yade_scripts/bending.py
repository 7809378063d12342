"""Compressed substrate mat and its three-point bending test (Debian python3 with libyade).

    python3 bending.py PARAMS.json OUTDIR

PARAMS.json holds every parameter, resolved to SI units and scaled for the fidelity profile by the
venv (`demcal.sim.params.bending_params`); nothing physical is set here. Phases:
  1. fill     particles generated without overlaps in a loose column inside the rectangular mould
              (floor, four side walls, all steel), settled by gravity for `settle_time`
  2. compress the ram (a steel plane) descends at `ram_speed` until its force reaches `max_force`
              (the lab pressure on the simulated mould area, see params.py)
  3. hold     the ram stands still for `hold_time` (simulated), as the lab machine holds "at preset
              displacement of the ram". The lab holds 60 s; the contact model
              has no creep or viscous relaxation, so a held packing only comes to rest: the short
              simulated hold stands for the whole lab hold (the force it loses is in compression.csv)
  4. unload   the ram retracts at `unload_speed`; springback = ram travel from the end of the hold to
              the moment its force reaches zero
  5. bond     the contact forces of the end of the hold set each bond's strength (contact mechanism
              `compaction_bonds`); the scene is rebuilt at the same positions with the bonded law
  6. eject    the mould walls are gone: the mat rests on the two support pins for `eject_time`;
              dimensions and bonded connectivity before/after are recorded
  7. bend     the loading pin descends at `loading_speed` at mid-span until the load has stayed
              below `stop_drop_fraction` of the peak over `post_peak_travel_factor` x thickness of
              travel (or the pin travelled `max_deflection_factor` x thickness); the stress is
              sigma = 3 F L / (2 b h^2), L the span, b the mould width, h the mat thickness at
              release (floor-to-ram gap when the ram came free)
Writes compression.csv (time_s, displacement_m, force_N, phase), bending.csv (displacement_m,
stress_Pa, force_N, stress_raw_Pa), particles.csv, bonds.csv (intact/broken), result.json, log.txt.
A run that diverges or leaves the domain exits 3 and writes no result.json.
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
from demcal_yade.packing import Species, Particle, species_counts, fill_box_to_volume  # noqa: E402
from demcal_yade.bodies import add_particles  # noqa: E402
from demcal_yade.watchdog import Watchdog  # noqa: E402


class Recorder:
    """A PyRunner that appends a row (from the current `probe`) every `every` steps."""

    def __init__(self, every):
        self.every = int(every)
        self.rows = []
        self.probe = None

    def engine(self):
        import __main__
        from yade import PyRunner
        __main__._demcal_record = self.record
        return PyRunner(command="_demcal_record()", iterPeriod=self.every, label="demcalRecorder")

    def record(self):
        if self.probe is not None:
            self.rows.append(self.probe())


def extents(ids):
    """(x_min, x_max, y_min, y_max, z_min, z_max) of the spheres `ids` (radii included)."""
    from yade import O
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    for i in ids:
        b = O.bodies[i]
        r = b.shape.radius
        for k in range(3):
            lo[k] = min(lo[k], b.state.pos[k] - r)
            hi[k] = max(hi[k], b.state.pos[k] + r)
    return lo, hi


def clusters(particle_ids, bonds_alive):
    """Connected components of particles (lists of sphere ids) over intact bonds; sizes, largest first."""
    owner = {}
    for n, ids in enumerate(particle_ids):
        for i in ids:
            owner[i] = n
    parent = list(range(len(particle_ids)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for i1, i2 in bonds_alive:
        a, b = find(owner[i1]), find(owner[i2])
        if a != b:
            parent[a] = b
    sizes = {}
    for n in range(len(particle_ids)):
        r = find(n)
        sizes[r] = sizes.get(r, 0) + 1
    return sorted(sizes.values(), reverse=True)


def intact_bonds(bond_keys):
    from yade import O
    alive = []
    for a, b in bond_keys:
        try:
            i = O.interactions[a, b]
        except (IndexError, KeyError, RuntimeError):
            continue
        if i.isReal and i.phys.isCohesive:
            alive.append((a, b))
    return alive


def moving_mean(values, w):
    out = []
    s = 0.0
    for k, v in enumerate(values):
        s += v
        if k >= w:
            s -= values[k - w]
        out.append(s / min(k + 1, w))
    return out


def run(params, outdir, log):
    from yade import O, utils, geom, Quaternion, Vector3
    t_wall = time.time()
    bp, num = params["bending"], params["numerics"]
    g = float(params.get("gravity", 9.81))
    ids, model = prepare(params)
    bonds_mech = model.mechanism("compaction_bonds")
    if bonds_mech is None:
        raise ValueError("contact_model.mechanisms must list 'compaction_bonds' for the mat")
    check_every = int(num.get("check_every", 50))

    # 1. fill: particles first, so their body ids are the same in the bonded scene
    species = [Species.from_params(m, p) for m, p in sorted(params["particles"].items())]
    lx, ly = float(bp["mould_length"]), float(bp["mould_width"])
    solid = lx * ly * float(bp["fill_height"]) * float(bp["settled_solid_fraction"])
    mix = params["mix"]
    counts = species_counts(species, solid, mix["volume_ratio"], mix.get("basis", "solid"),
                            mix.get("packing_fraction"))
    particles, column_top = fill_box_to_volume(int(params["seed"]), species, counts, lx / 2, ly / 2, 0.0,
                                               float(num.get("generation_solid_fraction", 0.3)))
    pids = add_particles(particles, ids, num.get("clump_discretization", 12))
    n_particles = len(pids)
    all_spheres = [i for p in pids for i in p]
    log(f"generated {n_particles} particles {counts} in a {lx * 1e3:.0f} x {ly * 1e3:.0f} mm mould, "
        f"{column_top * 1e3:.1f} mm loose column")
    steel = ids[bp.get("wall_material", "steel")]
    floor = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=steel))
    sides = [O.bodies.append(utils.wall((s * lx / 2, 0, 0), axis=0, material=steel)) for s in (-1, 1)] + \
            [O.bodies.append(utils.wall((0, s * ly / 2, 0), axis=1, material=steel)) for s in (-1, 1)]
    ram = O.bodies.append(utils.wall((0, 0, 1.05 * column_top), axis=2, material=steel))
    watch = model.bodies_needing_update(O.bodies) + [floor, ram] + sides
    half_diag = math.hypot(lx, ly) / 2
    wd = Watchdog(g, domain_radius=float(num.get("domain_radius_factor", 3)) * half_diag,
                  domain_top=3 * column_top, blowup_factor=float(num.get("blowup_factor", 2.0)),
                  check_every=check_every)
    rec = Recorder(num.get("record_every", 20))
    O.engines = standard_engines(model, gravity=(0, 0, -g),
                                 extra_after=model.engines(watch) + [wd.engine(), rec.engine()])
    dt = set_time_step(num["dt_safety"])
    radii = [O.bodies[i].shape.radius for i in all_spheres]
    d_mean = 2 * sum(radii) / len(radii)
    wd.calibrate(d_mean)
    log(f"dt = {dt:.3e} s ({num['dt_safety']} x P-wave), {len(all_spheres)} spheres")

    def phase(name, condition, max_time, fail_msg=None):
        t0 = O.time
        ok = run_until(lambda: wd.reason is not None or condition(),
                       max_steps=int(max_time / O.dt) + 1, check_every=check_every)
        wd.raise_if_tripped()
        if not ok and fail_msg:
            raise SimulationFailed(f"{name}: {fail_msg} within {max_time:.3g} s simulated")
        log(f"{name}: {O.time - t0:.4f} s simulated, step {O.iter}")
        return O.time - t0

    def top_of_mat():
        return max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in all_spheres)

    def ram_force():
        return float(O.forces.f(ram)[2])

    # settle under gravity in the mould (ram out of the way)
    phase("settle", lambda: False, float(num["settle_time"]))
    z_top = top_of_mat()
    O.bodies[ram].state.pos = Vector3(0, 0, z_top + 0.1 * d_mean)
    z_ram0 = O.bodies[ram].state.pos[2]
    state = {"phase": "compress"}
    rec.probe = lambda: (O.time, z_ram0 - O.bodies[ram].state.pos[2], ram_force(), state["phase"])

    # 2. compress to the target force
    f_max = float(bp["max_force"])
    v_ram = float(bp["ram_speed"])
    O.bodies[ram].state.vel = Vector3(0, 0, -v_ram)
    t_comp = phase("compress", lambda: ram_force() >= f_max, 1.2 * z_ram0 / v_ram,
                   fail_msg=f"ram never reached {f_max:.4g} N")
    O.bodies[ram].state.vel = Vector3(0, 0, 0)
    rec.record()                               # the stopping state itself, not the last sample
    peak_force = ram_force()

    # 3. hold (ram position held)
    state["phase"] = "hold"
    phase("hold", lambda: False, float(bp["hold_time"]))
    hold_forces = {}
    sphere_set = set(all_spheres)
    for i in O.interactions:
        if i.isReal and i.id1 in sphere_set and i.id2 in sphere_set:
            hold_forces[(min(i.id1, i.id2), max(i.id1, i.id2))] = float(i.phys.normalForce.norm())
    f_end_hold = ram_force()
    z_hold_end = O.bodies[ram].state.pos[2]
    thickness_hold = z_hold_end              # the floor is at z = 0
    log(f"hold: ram force {f_end_hold:.4g} N (peak {peak_force:.4g} N), mat {thickness_hold * 1e3:.2f} mm, "
        f"{len(hold_forces)} contacts")

    # 4. bond at the end of the hold: YADE cannot change the law of live contacts, so the scene is
    # rebuilt at the same positions (ids kept) with the bonded law, the mould and ram in place.
    # The mould floor is lifted onto the support pins of the bending rig, which wait below it.
    snapshot = []
    for n, sids in enumerate(pids):
        sph = [(tuple(O.bodies[i].state.pos), O.bodies[i].shape.radius) for i in sids]
        snapshot.append((particles[n].material, sph, particles[n].is_clump))
    t_compaction = O.time
    steps_compaction = O.iter
    comp_rows = rec.rows
    O.reset()
    bids = bonds_mech.create_materials(params.get("bonded_materials", params["materials"]),
                                       params.get("wall_materials", ["steel"]))
    bnames = {v: k for k, v in bids.items()}
    sr, pr = float(bp["support_radius"]), float(bp["pin_radius"])
    span = float(bp["span"])
    z_support = sr + float(bp.get("floor_clearance_factor", 1.0)) * thickness_hold  # support pin axis
    gap = float(bp.get("pin_gap_factor", 0.05)) * d_mean
    shift = z_support + sr + gap                   # the mould floor, just above the supports
    import numpy as np
    new_particles = [Particle(m, np.array([[p[0], p[1], p[2] + shift, r] for p, r in sph]), is_clump=c)
                     for m, sph, c in snapshot]
    new_pids = add_particles(new_particles, bids, num.get("clump_discretization", 12))
    if new_pids != pids:
        raise RuntimeError("bonded scene: body ids differ from the compaction scene")
    bsteel = bids[bp.get("wall_material", "steel")]
    O.bodies.append(utils.wall((0, 0, 0), axis=2, material=bsteel))   # catches broken pieces
    floor = O.bodies.append(utils.wall((0, 0, shift), axis=2, material=bsteel))
    sides = [O.bodies.append(utils.wall((s_ * lx / 2, 0, 0), axis=0, material=bsteel)) for s_ in (-1, 1)] + \
            [O.bodies.append(utils.wall((0, s_ * ly / 2, 0), axis=1, material=bsteel)) for s_ in (-1, 1)]
    ram = O.bodies.append(utils.wall((0, 0, z_hold_end + shift), axis=2, material=bsteel))
    pin_len = ly + 4 * d_mean
    along_y = Quaternion((1, 0, 0), math.pi / 2)
    segs = int(bp.get("pin_segments", 24))

    def pin(x, z, r):
        return list(O.bodies.append(geom.facetCylinder((x, 0, z), r, pin_len, orientation=along_y,
                                                       segmentsNumber=segs, wallMask=4, material=bsteel)))

    supports = pin(-span / 2, z_support, sr) + pin(span / 2, z_support, sr)
    ip2, law = bonds_mech.functors(bond_until_iter=1)
    from yade import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Facet_Aabb, Bo1_Wall_Aabb,
                      InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ig2_Facet_Sphere_ScGeom,
                      Ig2_Wall_Sphere_ScGeom, NewtonIntegrator)
    reach = float(bp.get("bond_reach", 1.0))
    bo1s = Bo1_Sphere_Aabb(aabbEnlargeFactor=reach) if reach > 1 else Bo1_Sphere_Aabb()
    ig2ss = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=reach) if reach > 1 else Ig2_Sphere_Sphere_ScGeom()
    wd = Watchdog(g, domain_radius=float(num.get("domain_radius_factor", 3)) * half_diag,
                  domain_top=3 * (shift + column_top), blowup_factor=float(num.get("blowup_factor", 2.0)),
                  check_every=check_every)
    rec = Recorder(num.get("record_every", 20))
    rec.rows = comp_rows
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([bo1s, Bo1_Facet_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop([ig2ss, Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [ip2], [law]),
        # JCFpm has no contact damping: local (non-viscous) damping, as in bonded-particle models
        NewtonIntegrator(gravity=(0, 0, -g), damping=float(num["newton_damping"]), label="newton"),
        wd.engine(), rec.engine(),
    ]
    dt_bonded = set_time_step(num["dt_safety"])   # the bonded moduli may differ (bonded_materials)
    O.step()                                   # bonds form on every contact present now
    if reach > 1:
        bo1s.aabbEnlargeFactor = -1
        ig2ss.interactionDetectionFactor = -1
    bonds = bonds_mech.install(hold_forces, bnames)
    bond_keys = [(a, b) for a, b, _, _ in bonds]
    wd.calibrate(d_mean)
    fn_list = sorted(b[2] for b in bonds)
    log(f"bonded: {len(bonds)} bonds, F_n,max median {fn_list[len(fn_list) // 2]:.4g} N "
        f"(min {fn_list[0]:.4g}, max {fn_list[-1]:.4g})")
    cl0 = clusters(pids, bond_keys)
    def ram_force():
        return float(O.forces.f(ram)[2])

    state["phase"] = "bonded-hold"
    rec.probe = lambda: (t_compaction + O.time, z_ram0 + shift - O.bodies[ram].state.pos[2], ram_force(),
                         state["phase"])
    phase("bonded-hold", lambda: False, float(num["unload_rest_time"]))

    # 5. unload: retract until the ram comes free, then a little further, then rest
    state["phase"] = "unload"
    v_un = float(bp["unload_speed"])
    z_before = O.bodies[ram].state.pos[2]
    O.bodies[ram].state.vel = Vector3(0, 0, v_un)
    free_tol = float(num.get("unload_free_force_fraction", 1e-3)) * f_max
    phase("unload", lambda: ram_force() <= free_tol, 2 * thickness_hold / v_un + float(bp["hold_time"]),
          fail_msg="the ram never came free")
    springback = O.bodies[ram].state.pos[2] - z_before
    z_free = O.bodies[ram].state.pos[2]
    phase("unload-clear", lambda: O.bodies[ram].state.pos[2] - z_free >= 0.5 * d_mean, d_mean / v_un)
    O.bodies[ram].state.vel = Vector3(0, 0, 0)
    phase("unload-rest", lambda: False, float(num["unload_rest_time"]))
    rec.probe = None
    compression_rows = list(comp_rows)
    max_comp_force = max(r[2] for r in compression_rows)
    lo_m, hi_m = extents(all_spheres)
    dims_mould = [hi_m[k] - lo_m[k] for k in range(3)]
    log(f"unloaded: springback {springback * 1e3:.3f} mm, mat {dims_mould[0] * 1e3:.1f} x "
        f"{dims_mould[1] * 1e3:.1f} x {dims_mould[2] * 1e3:.2f} mm")

    # 6. eject: mould walls, floor and ram are removed; the mat settles onto the support pins
    for wid in sides + [floor, ram]:
        O.bodies.erase(wid)
    phase("eject", lambda: False, float(bp["eject_time"]))
    lo_e, hi_e = extents(all_spheres)
    dims_eject = [hi_e[k] - lo_e[k] for k in range(3)]
    cl1 = clusters(pids, intact_bonds(bond_keys))
    dim_change = [abs(dims_eject[k] - dims_mould[k]) / dims_mould[k] for k in range(3)]
    log(f"ejected: {cl1[0]}/{n_particles} particles in the largest bonded cluster "
        f"({len(cl1)} clusters), dimension change {max(dim_change) * 100:.2f} %")
    z_pin0 = hi_e[2] + pr + gap
    loader = pin(0.0, z_pin0, pr)

    # 7. three-point bending
    # nominal specimen section, as a lab takes it from the mould: width = mould width, thickness =
    # floor-to-ram gap when the ram came free (under load + springback). The particle extents are
    # larger by the particles' overlaps with the walls (up to ~0.7 r at 2 MPa/E): they are
    # reported, not used.
    b_w, h = ly, z_free - shift
    z_top_e = hi_e[2]
    v_pin = float(bp["loading_speed"])
    z_pin_start = O.bodies[loader[0]].state.pos[2]
    contact_z = z_top_e + pr          # pin axis height at first contact with the mat's top

    def pin_force():
        return float(sum(O.forces.f(i)[2] for i in loader))

    def support_force():
        return float(-sum(O.forces.f(i)[2] for i in supports))

    def pin_disp():
        return (contact_z - (O.bodies[loader[0]].state.pos[2] - z_pin_start + z_pin0))

    rec.rows = []
    rec.probe = lambda: (pin_disp(), pin_force(), support_force())
    for i in loader:
        O.bodies[i].state.vel = Vector3(0, 0, -v_pin)
    win = int(num.get("smoothing_window", 5))
    drop = float(bp["stop_drop_fraction"])
    max_defl = float(bp["max_deflection_factor"]) * h

    post_travel = float(bp.get("post_peak_travel_factor", 0.1)) * h

    def broken():
        """Failure: the smoothed load has stayed below stop_drop_fraction x peak over the last
        post_peak_travel of pin travel (a contact bump or ringing recovers within that)."""
        rows = [r for r in rec.rows if r[0] > 0]
        if len(rows) < win + 2:
            return False
        d = [r[0] for r in rows]
        f = moving_mean([r[1] for r in rows], win)
        k = max(range(len(f)), key=f.__getitem__)
        if f[k] <= 0 or d[-1] - d[k] < post_travel:
            return False
        recent = [fv for dv, fv in zip(d, f) if dv >= d[-1] - post_travel]
        return max(recent) <= drop * f[k]

    t_bend = phase("bend", lambda: broken() or pin_disp() >= max_defl,
                   (max_defl + gap + pr) / v_pin * 1.2 + 0.01)
    rows = [r for r in rec.rows if r[0] > 0]
    touch = next((k for k, r in enumerate(rows) if r[1] > 0), None)
    if touch is None or len(rows) - touch < 3:
        raise SimulationFailed("bend: the loading pin never reached the mat")
    d0 = rows[touch - 1][0] if touch > 0 else 0.0   # displacement counted from the first touch
    rows = [(r[0] - d0, r[1], r[2]) for r in rows[max(touch - 1, 0):]]
    to_stress = 3 * span / (2 * b_w * h * h)
    f_s = moving_mean([r[1] for r in rows], win)
    curve = [(r[0], fs * to_stress, fs, r[1] * to_stress, r[2]) for r, fs in zip(rows, f_s)]
    k_peak = max(range(len(curve)), key=lambda k: curve[k][1])
    failed = broken()
    alive = set(intact_bonds(bond_keys))
    cl2 = clusters(pids, alive)

    # outputs
    write_csv_atomic(os.path.join(outdir, "compression.csv"), ("time_s", "displacement_m", "force_N", "phase"),
                     compression_rows)
    write_csv_atomic(os.path.join(outdir, "bending.csv"),
                     ("displacement_m", "stress_Pa", "force_N", "stress_raw_Pa", "support_force_N"), curve)
    owner = {i: (n if len(sids) > 1 else -1) for n, sids in enumerate(pids) for i in sids}
    prow = []
    for i in all_spheres:
        b = O.bodies[i]
        x, y, z = b.state.pos
        prow.append((i, float(x), float(y), float(z), float(b.shape.radius), bnames[b.material.id], owner[i]))
    write_csv_atomic(os.path.join(outdir, "particles.csv"),
                     ("id", "x", "y", "z", "radius", "material", "clump_id"), prow)
    brow = []
    for a, b_, fn, fs in bonds:
        pa, pb = O.bodies[a].state.pos, O.bodies[b_].state.pos
        brow.append((a, b_, float(pa[0]), float(pa[1]), float(pa[2]), float(pb[0]), float(pb[1]), float(pb[2]),
                     int((a, b_) in alive), fn, fs))
    write_csv_atomic(os.path.join(outdir, "bonds.csv"),
                     ("id1", "id2", "x1", "y1", "z1", "x2", "y2", "z2", "intact", "fn_max_N", "fs_max_N"), brow)
    geometry = {"span_m": span, "width_m": b_w, "thickness_m": h, "extent_width_m": dims_eject[1],
                "extent_thickness_m": dims_eject[2], "support_axis_z_m": z_support,
                "pin_contact_z_m": contact_z}
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "test": "bending", "seed": int(params["seed"]),
        "n_particles": n_particles, "n_spheres": len(all_spheres), "counts": counts,
        "dt_s": dt, "dt_bonded_s": dt_bonded, "steps_total": steps_compaction + O.iter,
        "steps_compaction": steps_compaction, "simulated_time_compaction_s": t_compaction,
        "simulated_time_bonded_s": O.time,
        "compression_time_s": t_comp, "max_compression_force_N": max_comp_force,
        "target_compression_force_N": f_max, "ram_force_end_of_hold_N": f_end_hold,
        "thickness_under_load_m": thickness_hold, "springback_m": springback,
        "mat_dimensions_in_mould_m": dims_mould, "mat_dimensions_ejected_m": dims_eject,
        "ejection_dimension_change": dim_change,
        "n_bonds": len(bonds), "bond_strength_median_N": fn_list[len(fn_list) // 2],
        "clusters_at_bonding": cl0, "clusters_after_ejection": cl1[:10],
        "n_clusters_after_ejection": len(cl1),
        "largest_cluster_fraction_after_ejection": cl1[0] / n_particles,
        "bonds_broken_in_bending": len(bonds) - len(alive),
        "largest_cluster_fraction_after_bending": cl2[0] / n_particles,
        "bending_time_s": t_bend, "failure_detected": bool(failed),
        "bending_strength_Pa": curve[k_peak][1], "peak_force_N": curve[k_peak][2],
        "peak_displacement_m": curve[k_peak][0], "final_stress_Pa": curve[-1][1],
        "bending_geometry": geometry,
        "wall_time_s": time.time() - t_wall,
    })
    log(f"done: strength {curve[k_peak][1]:.4g} Pa at {curve[k_peak][0] * 1e3:.2f} mm "
        f"(F {curve[k_peak][2]:.4g} N), {len(bonds) - len(alive)} bonds broken, {O.iter} steps, "
        f"{time.time() - t_wall:.1f} s wall")


if __name__ == "__main__":
    main_guard(run)
