"""Compressed substrate mat and its three-point bending test (Debian python3 with libyade).

    python3 bending.py PARAMS.json OUTDIR

PARAMS.json holds every parameter, resolved to SI units and scaled for the fidelity profile by the
venv (`demcal.sim.bending_params`); nothing is defaulted here. Phases:
  1. fill     particles generated without overlaps in a loose column inside the rectangular mould
              (floor, four side walls, all steel), settled by gravity for `settle_time`; with the
              mechanism `agglomerates` a share of the free spheres is replaced by bonded lumps,
              which stay lumps (CohFrict bonds) through press and hold; the bonded scene of phase
              4 bonds every contact anew (compaction_bonds), lump members included
  2. press    the ram (a steel plane) descends at `ram_speed` until its force reaches `max_force`
              (the lab pressure on the simulated mould area, see bending_params.py); phase "compress"
  3. hold     the ram stands still for `hold_time` (simulated), as the lab machine holds "at preset
              displacement of the ram". The lab holds `lab_hold_time` (60 s); the calibrated
              contact model has no creep, so a held packing only comes to rest: the short
              simulated hold stands for the whole lab hold (the force it loses is in compression.csv).
              With the mechanism `hold_relaxation` listed, its clock runs on lab time during the
              hold only (lab_hold_time / hold_time lab s per simulated s; stopped before and after)
  4. bond     the contact forces of the end of the hold set each bond's strength (contact mechanism
              `compaction_bonds`); the scene is rebuilt at the same positions with the bonded law,
              lifted above the support pins of the bending rig, and held for `unload_rest_time`
  5. unload   the ram retracts at `unload_speed`; springback = ram travel from the end of the hold to
              the moment its force reaches zero
  6. eject    the mould walls are gone: the mat rests on the two support pins for `eject_time`;
              dimensions and bonded connectivity before/after are recorded
  7. bend     the loading pin descends at `loading_speed` at mid-span until the load has stayed
              below `stop_drop_fraction` of the peak over `post_peak_travel_factor` x thickness of
              travel (or the pin travelled `max_deflection_factor` x thickness); the stress is
              sigma = 3 F L / (2 b h^2), L the span, b the mould width, h the mat thickness at
              release (floor-to-ram gap when the ram came free)
Writes compression.csv (time_s, displacement_m, force_N, phase), bending.csv (displacement_m,
stress_Pa, force_N, stress_raw_Pa, support_force_N), particles.csv, bonds.csv (intact/broken),
result.json, log.txt. A run that diverges or leaves the domain exits 3 and writes no result.json.
"""
import math
import os
import sys
import time
from types import SimpleNamespace

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before yade loads OpenMP: idle threads spin otherwise
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from demcal_yade.io import main_guard, write_json_atomic, write_csv_atomic, SimulationFailed  # noqa: E402
from demcal_yade.scene import prepare, set_time_step  # noqa: E402
from demcal_yade.engines import standard_engines  # noqa: E402
from demcal_yade.loop import run_until  # noqa: E402
from demcal_yade.packing import Species, Particle, species_counts, fill_box_to_volume  # noqa: E402
from demcal_yade.bodies import add_particles, extents, split_lumps  # noqa: E402
from demcal_yade.contact.agglomerates import lumped_counts, bond_lumps  # noqa: E402
from demcal_yade.watchdog import Watchdog  # noqa: E402
from demcal_yade.recorder import Recorder  # noqa: E402
from demcal_yade.clusters import clusters  # noqa: E402
from demcal_yade.bend_curve import load_dropped, stress_curve  # noqa: E402
from demcal_yade.contact.compaction_bonds import (contact_normal_forces, intact_bonds,  # noqa: E402
                                                  reach_functors, stop_reach)


def read_parameters(params):
    """Every scalar the phases use, read once (keys and defaults of the params.json interface)."""
    bp, num = params["bending"], params["numerics"]
    return SimpleNamespace(
        seed=int(params["seed"]), g=float(params["gravity"]),
        # mould, fill and press
        lx=float(bp["mould_length"]), ly=float(bp["mould_width"]), fill_height=float(bp["fill_height"]),
        settled_solid_fraction=float(bp["settled_solid_fraction"]),
        wall_material=bp["wall_material"],
        max_force=float(bp["max_force"]), ram_speed=float(bp["ram_speed"]),
        hold_time=float(bp["hold_time"]), lab_hold_time=float(bp["lab_hold_time"]),
        unload_speed=float(bp["unload_speed"]),
        # the bonded scene and the bending rig
        bonded_materials=params["bonded_materials"],
        wall_materials=params["wall_materials"],
        support_radius=float(bp["support_radius"]), pin_radius=float(bp["pin_radius"]), span=float(bp["span"]),
        floor_clearance_factor=float(bp["floor_clearance_factor"]),
        pin_gap_factor=float(bp["pin_gap_factor"]), pin_segments=int(bp["pin_segments"]),
        bond_reach=float(bp["bond_reach"]), eject_time=float(bp["eject_time"]),
        loading_speed=float(bp["loading_speed"]), stop_drop_fraction=float(bp["stop_drop_fraction"]),
        max_deflection_factor=float(bp["max_deflection_factor"]),
        post_peak_travel_factor=float(bp["post_peak_travel_factor"]),
        # numerics
        check_every=int(num["check_every"]), dt_safety=num["dt_safety"],
        generation_solid_fraction=float(num["generation_solid_fraction"]),
        clump_discretization=num["clump_discretization"], record_every=num["record_every"],
        domain_radius_factor=float(num["domain_radius_factor"]),
        blowup_factor=float(num["blowup_factor"]), settle_time=float(num["settle_time"]),
        newton_damping=float(num["newton_damping"]), unload_rest_time=float(num["unload_rest_time"]),
        unload_free_force_fraction=float(num["unload_free_force_fraction"]),
        smoothing_window=int(num["smoothing_window"]),
    )


class Rig:
    """The mat, the mould, the pins and what the phases hand on to each other (YADE body ids, the
    recorder that samples every scene, the current scene's watchdog, values measured so far)."""

    def __init__(self, p, log, particles, pids):
        self.p, self.log = p, log
        self.particles, self.pids = particles, pids
        self.all_spheres = [i for q in pids for i in q]
        self.rec = Recorder(p.record_every)
        self.stage = None          # the `phase` column of compression.csv
        self.result = {}           # result.json entries, filled in by the phases

    def watchdog(self, domain_top):
        """A new watchdog for the scene being built."""
        p = self.p
        self.wd = Watchdog(p.g, domain_radius=p.domain_radius_factor * math.hypot(p.lx, p.ly) / 2,
                           domain_top=domain_top, blowup_factor=p.blowup_factor, check_every=p.check_every)
        return self.wd

    def mould(self, z_floor, z_ram, material):
        """Floor, four side walls and the ram of the mould (planes)."""
        from yade import O, utils
        lx, ly = self.p.lx, self.p.ly
        self.floor = O.bodies.append(utils.wall((0, 0, z_floor), axis=2, material=material))
        self.sides = [O.bodies.append(utils.wall((s * lx / 2, 0, 0), axis=0, material=material))
                      for s in (-1, 1)] + \
                     [O.bodies.append(utils.wall((0, s * ly / 2, 0), axis=1, material=material))
                      for s in (-1, 1)]
        self.ram = O.bodies.append(utils.wall((0, 0, z_ram), axis=2, material=material))

    def pin(self, x, z, r):
        """A rig pin across the mould width (facet cylinder along y, open ends); its facet ids."""
        from yade import O, geom, Quaternion
        return list(O.bodies.append(geom.facetCylinder(
            (x, 0, z), r, self.p.ly + 4 * self.d_mean, orientation=Quaternion((1, 0, 0), math.pi / 2),
            segmentsNumber=self.p.pin_segments, wallMask=4, material=self.steel)))

    def advance(self, name, condition, max_time, fail_msg=None):
        """Run until condition() (or the watchdog trips, or max_time simulated); simulated seconds."""
        from yade import O
        t0 = O.time
        ok = run_until(lambda: self.wd.reason is not None or condition(),
                       max_steps=int(max_time / O.dt) + 1, check_every=self.p.check_every)
        self.wd.raise_if_tripped()
        if not ok and fail_msg:
            raise SimulationFailed(f"{name}: {fail_msg} within {max_time:.3g} s simulated")
        self.log(f"{name}: {O.time - t0:.4f} s simulated, step {O.iter}")
        return O.time - t0

    def ram_force(self):
        from yade import O
        return float(O.forces.f(self.ram)[2])

    def ram_z(self):
        from yade import O
        return O.bodies[self.ram].state.pos[2]

    def move(self, ids, vz):
        from yade import O, Vector3
        for i in ids:
            O.bodies[i].state.vel = Vector3(0, 0, vz)


def fill(params, p, ids, model, log):
    """1. A loose column of particles in the mould, settled by gravity. Particles are added before
    any wall, so that their body ids are the same in the bonded scene."""
    from yade import O
    species = [Species.from_params(m, q) for m, q in sorted(params["particles"].items())]
    solid = p.lx * p.ly * p.fill_height * p.settled_solid_fraction
    mix = params["mix"]
    counts = species_counts(species, solid, mix["volume_ratio"], mix["basis"],
                            mix.get("packing_fraction"))
    lumps = model.mechanism("agglomerates")
    species, fill_counts = lumped_counts(lumps, params, species, counts)
    particles, column_top = fill_box_to_volume(p.seed, species, fill_counts, p.lx / 2, p.ly / 2, 0.0,
                                               p.generation_solid_fraction)
    # lump members are free spheres in YADE: one particle each for the rig (clusters, rebuild)
    rig = Rig(p, log, *split_lumps(particles, add_particles(particles, ids, p.clump_discretization, lumps)))
    rig.column_top = column_top
    rig.lumps = lumps
    log(f"generated {len(particles)} particles {fill_counts} in a {p.lx * 1e3:.0f} x {p.ly * 1e3:.0f} mm mould, "
        f"{column_top * 1e3:.1f} mm loose column")
    rig.mould(0, 1.05 * column_top, ids[p.wall_material])
    watch = model.bodies_needing_update(O.bodies) + [rig.floor, rig.ram] + rig.sides
    wd = rig.watchdog(3 * column_top)
    O.engines = standard_engines(model, gravity=(0, 0, -p.g),
                                 extra_after=model.engines(watch) + [wd.engine(), rig.rec.engine()])
    dt = set_time_step(p.dt_safety)
    radii = [O.bodies[i].shape.radius for i in rig.all_spheres]
    rig.d_mean = 2 * sum(radii) / len(radii)
    wd.calibrate(rig.d_mean)
    bond_lumps(lumps, log)
    log(f"dt = {dt:.3e} s ({p.dt_safety} x P-wave), {len(rig.all_spheres)} spheres")
    rig.result.update({"n_particles": len(rig.pids), "n_spheres": len(rig.all_spheres), "counts": counts,
                       "dt_s": dt})
    rig.advance("settle", lambda: False, p.settle_time)   # ram out of the way
    return rig


def press(rig, p):
    """2. The ram, put just above the settled mat, descends until its force reaches max_force."""
    from yade import O, Vector3
    z_top = max(O.bodies[i].state.pos[2] + O.bodies[i].shape.radius for i in rig.all_spheres)
    O.bodies[rig.ram].state.pos = Vector3(0, 0, z_top + 0.1 * rig.d_mean)
    rig.z_ram0 = rig.ram_z()
    rig.stage = "compress"
    rig.rec.probe = lambda: (O.time, rig.z_ram0 - rig.ram_z(), rig.ram_force(), rig.stage)
    rig.move([rig.ram], -p.ram_speed)
    t_comp = rig.advance("compress", lambda: rig.ram_force() >= p.max_force, 1.2 * rig.z_ram0 / p.ram_speed,
                         fail_msg=f"ram never reached {p.max_force:.4g} N")
    rig.move([rig.ram], 0)
    rig.rec.record()                           # the stopping state itself, not the last sample
    rig.peak_force = rig.ram_force()
    rig.result.update({"compression_time_s": t_comp, "target_compression_force_N": p.max_force})


def hold(rig, p, relax=None, consolidation=None):
    """3. The ram position is held; returns the sphere-sphere normal forces at the end (they set
    the bond strengths). `relax`: the hold_relaxation mechanism, whose clock runs on lab time
    during the hold only, so the relaxation at its end is the law's at the lab's hold time."""
    from yade import O
    rig.stage = "hold"
    t_hold = O.time
    if relax is not None:
        relax.run_clock(p.lab_hold_time / p.hold_time)
    rig.advance("hold", lambda: False, p.hold_time)
    if relax is not None:
        relax.freeze_clock()
        rig.result["hold_relaxation"] = {**relaxation_facts(relax, p), "hold_start_time_s": t_hold}
    if rig.lumps is not None:   # the compaction scene, with its lumps, ends here
        rig.result["agglomerates"] = rig.lumps.summary()
    hold_forces = contact_normal_forces(rig.all_spheres)
    # the adhesion consolidation built, per contact, for the bonds (the scene is rebuilt next)
    rig.pull_offs = consolidation.pull_offs() if consolidation is not None else None
    if rig.pull_offs:
        po = sorted(rig.pull_offs.values())
        rig.result["consolidation_adhesion"] = {"contacts_end_of_hold": len(po),
                                                "pull_off_median_N": po[len(po) // 2], "pull_off_max_N": po[-1]}
    f_end_hold = rig.ram_force()
    rig.z_hold_end = rig.ram_z()
    rig.thickness_hold = rig.z_hold_end     # the floor is at z = 0
    rig.log(f"hold: ram force {f_end_hold:.4g} N (peak {rig.peak_force:.4g} N), mat "
            f"{rig.thickness_hold * 1e3:.2f} mm, {len(hold_forces)} contacts")
    rig.t_compaction, rig.steps_compaction = O.time, O.iter
    rig.result.update({"ram_force_end_of_hold_N": f_end_hold, "thickness_under_load_m": rig.thickness_hold,
                       "steps_compaction": O.iter, "simulated_time_compaction_s": O.time})
    return hold_forces


def relaxation_facts(relax, p):
    """What the hold_relaxation mechanism did over the hold (result.json)."""
    return {"alpha": relax.alpha, "tau_lab_s": relax.tau, "lab_hold_time_s": p.lab_hold_time,
            "simulated_hold_time_s": p.hold_time, "clock_scale": p.lab_hold_time / p.hold_time,
            "clock_at_hold_end_s": relax.lab0,
            # a contact loaded through the whole hold keeps this share of its force
            "predicted_force_ratio": 1.0 - relax.relaxed_share(p.lab_hold_time)}


def rebuild_bonded(rig, p, bonds_mech):
    """The scene of phase 4: YADE cannot change the law of live contacts, so it is rebuilt at the
    same positions (same body ids) with the bonded materials, the mould and ram in place, the
    mould floor lifted onto the support pins of the bending rig, which wait below it."""
    import numpy as np
    from yade import O, utils
    snapshot = [(rig.particles[n].material,
                 [(tuple(O.bodies[i].state.pos), O.bodies[i].shape.radius) for i in sids],
                 rig.particles[n].is_clump) for n, sids in enumerate(rig.pids)]
    O.reset()
    bids = bonds_mech.create_materials(p.bonded_materials, p.wall_materials)
    rig.material_names = {v: k for k, v in bids.items()}
    sr = p.support_radius
    rig.z_support = sr + p.floor_clearance_factor * rig.thickness_hold   # support pin axis
    rig.gap = p.pin_gap_factor * rig.d_mean
    rig.shift = rig.z_support + sr + rig.gap     # the mould floor, just above the supports
    shifted = [Particle(m, np.array([[q[0], q[1], q[2] + rig.shift, r] for q, r in sph]), is_clump=c)
               for m, sph, c in snapshot]
    if add_particles(shifted, bids, p.clump_discretization) != rig.pids:
        raise RuntimeError("bonded scene: body ids differ from the compaction scene")
    rig.steel = bids[p.wall_material]
    O.bodies.append(utils.wall((0, 0, 0), axis=2, material=rig.steel))   # catches broken pieces
    rig.mould(rig.shift, rig.z_hold_end + rig.shift, rig.steel)
    rig.supports = rig.pin(-p.span / 2, rig.z_support, sr) + rig.pin(p.span / 2, rig.z_support, sr)


def bond(rig, p, bonds_mech, hold_forces):
    """4. Bond every contact of the end of the hold (strengths from its hold force), then hold the
    bonded mat in the closed mould."""
    from yade import O
    rebuild_bonded(rig, p, bonds_mech)
    bo1s, ig2ss = reach_functors(p.bond_reach)
    wd = rig.watchdog(3 * (rig.shift + rig.column_top))
    # JCFpm has no contact damping: local (non-viscous) damping, as in bonded-particle models
    O.engines = standard_engines(functors=bonds_mech.functors(bond_until_iter=1), sphere_aabb=bo1s,
                                 sphere_geom=ig2ss, gravity=(0, 0, -p.g), damping=p.newton_damping,
                                 extra_after=[wd.engine(), rig.rec.engine()])
    dt_bonded = set_time_step(p.dt_safety)     # the bonded moduli may differ (bonded_materials)
    O.step()                                   # bonds form on every contact present now
    stop_reach(bo1s, ig2ss, p.bond_reach)
    rig.bonds = bonds_mech.install(hold_forces, rig.material_names, rig.pull_offs)
    rig.bond_keys = [(a, b) for a, b, _, _ in rig.bonds]
    wd.calibrate(rig.d_mean)
    fn_list = sorted(b[2] for b in rig.bonds)
    rig.log(f"bonded: {len(rig.bonds)} bonds, F_n,max median {fn_list[len(fn_list) // 2]:.4g} N "
            f"(min {fn_list[0]:.4g}, max {fn_list[-1]:.4g})")
    rig.result.update({"dt_bonded_s": dt_bonded, "n_bonds": len(rig.bonds),
                       "bond_strength_median_N": fn_list[len(fn_list) // 2],
                       "clusters_at_bonding": clusters(rig.pids, rig.bond_keys)})
    rig.stage = "bonded-hold"
    rig.rec.probe = lambda: (rig.t_compaction + O.time, rig.z_ram0 + rig.shift - rig.ram_z(), rig.ram_force(),
                             rig.stage)
    rig.advance("bonded-hold", lambda: False, p.unload_rest_time)


def unload(rig, p):
    """5. Retract the ram until it comes free (springback), a little further, then rest."""
    rig.stage = "unload"
    v_un = p.unload_speed
    z_before = rig.ram_z()
    rig.move([rig.ram], v_un)
    free_tol = p.unload_free_force_fraction * p.max_force
    rig.advance("unload", lambda: rig.ram_force() <= free_tol, 2 * rig.thickness_hold / v_un + p.hold_time,
                fail_msg="the ram never came free")
    springback = rig.ram_z() - z_before
    rig.z_free = rig.ram_z()
    rig.advance("unload-clear", lambda: rig.ram_z() - rig.z_free >= 0.5 * rig.d_mean, rig.d_mean / v_un)
    rig.move([rig.ram], 0)
    rig.advance("unload-rest", lambda: False, p.unload_rest_time)
    rig.rec.probe = None
    rig.compression_rows = list(rig.rec.rows)
    lo_m, hi_m = extents(rig.all_spheres)
    rig.dims_mould = [hi_m[k] - lo_m[k] for k in range(3)]
    rig.log(f"unloaded: springback {springback * 1e3:.3f} mm, mat {rig.dims_mould[0] * 1e3:.1f} x "
            f"{rig.dims_mould[1] * 1e3:.1f} x {rig.dims_mould[2] * 1e3:.2f} mm")
    rig.result.update({"springback_m": springback, "mat_dimensions_in_mould_m": rig.dims_mould,
                       "max_compression_force_N": max(r[2] for r in rig.compression_rows)})


def eject(rig, p):
    """6. Mould walls, floor and ram are removed; the mat settles onto the support pins."""
    from yade import O
    for wid in rig.sides + [rig.floor, rig.ram]:
        O.bodies.erase(wid)
    rig.advance("eject", lambda: False, p.eject_time)
    lo_e, hi_e = extents(rig.all_spheres)
    rig.dims_eject = [hi_e[k] - lo_e[k] for k in range(3)]
    cl1 = clusters(rig.pids, intact_bonds(rig.bond_keys))
    dim_change = [abs(rig.dims_eject[k] - rig.dims_mould[k]) / rig.dims_mould[k] for k in range(3)]
    n = len(rig.pids)
    rig.log(f"ejected: {cl1[0]}/{n} particles in the largest bonded cluster "
            f"({len(cl1)} clusters), dimension change {max(dim_change) * 100:.2f} %")
    rig.z_top_e = hi_e[2]
    rig.z_pin0 = hi_e[2] + p.pin_radius + rig.gap
    rig.loader = rig.pin(0.0, rig.z_pin0, p.pin_radius)
    rig.result.update({"mat_dimensions_ejected_m": rig.dims_eject, "ejection_dimension_change": dim_change,
                       "clusters_after_ejection": cl1[:10], "n_clusters_after_ejection": len(cl1),
                       "largest_cluster_fraction_after_ejection": cl1[0] / n})


def bend(rig, p):
    """7. Three-point bending: the loading pin descends at mid-span until the mat has failed (or
    the pin travelled max_deflection_factor x thickness). Nominal section, as a lab takes it from
    the mould: width = mould width, thickness = floor-to-ram gap when the ram came free (under load
    + springback). The particle extents are larger by the particles' overlaps with the walls (up to
    ~0.7 r at 2 MPa/E): they are reported, not used."""
    from yade import O
    b_w, h = p.ly, rig.z_free - rig.shift
    loader, supports = rig.loader, rig.supports
    z_pin_start = O.bodies[loader[0]].state.pos[2]
    contact_z = rig.z_top_e + p.pin_radius    # pin axis height at first contact with the mat's top

    def pin_force():
        return float(sum(O.forces.f(i)[2] for i in loader))

    def support_force():
        return float(-sum(O.forces.f(i)[2] for i in supports))

    def pin_disp():
        return (contact_z - (O.bodies[loader[0]].state.pos[2] - z_pin_start + rig.z_pin0))

    rig.rec.rows = []
    rig.rec.probe = lambda: (pin_disp(), pin_force(), support_force())
    rig.move(loader, -p.loading_speed)
    win = p.smoothing_window
    max_defl = p.max_deflection_factor * h
    post_travel = p.post_peak_travel_factor * h

    def broken():
        return load_dropped(rig.rec.rows, win, p.stop_drop_fraction, post_travel)

    t_bend = rig.advance("bend", lambda: broken() or pin_disp() >= max_defl,
                         (max_defl + rig.gap + p.pin_radius) / p.loading_speed * 1.2 + 0.01)
    rig.curve = stress_curve(rig.rec.rows, win, 3 * p.span / (2 * b_w * h * h))
    k_peak = max(range(len(rig.curve)), key=lambda k: rig.curve[k][1])
    failed = broken()
    rig.alive = set(intact_bonds(rig.bond_keys))
    peak = rig.curve[k_peak]
    rig.result.update({
        "bonds_broken_in_bending": len(rig.bonds) - len(rig.alive),
        "largest_cluster_fraction_after_bending": clusters(rig.pids, rig.alive)[0] / len(rig.pids),
        "bending_time_s": t_bend, "failure_detected": bool(failed),
        "bending_strength_Pa": peak[1], "peak_force_N": peak[2], "peak_displacement_m": peak[0],
        "final_stress_Pa": rig.curve[-1][1],
        "bending_geometry": {"span_m": p.span, "width_m": b_w, "thickness_m": h,
                             "extent_width_m": rig.dims_eject[1], "extent_thickness_m": rig.dims_eject[2],
                             "support_axis_z_m": rig.z_support, "pin_contact_z_m": contact_z}})


def write_tables(rig, outdir):
    """compression.csv, bending.csv, particles.csv (final state), bonds.csv (intact or broken)."""
    from yade import O
    write_csv_atomic(os.path.join(outdir, "compression.csv"), ("time_s", "displacement_m", "force_N", "phase"),
                     rig.compression_rows)
    write_csv_atomic(os.path.join(outdir, "bending.csv"),
                     ("displacement_m", "stress_Pa", "force_N", "stress_raw_Pa", "support_force_N"), rig.curve)
    owner = {i: (n if len(sids) > 1 else -1) for n, sids in enumerate(rig.pids) for i in sids}
    prow = []
    for i in rig.all_spheres:
        b = O.bodies[i]
        x, y, z = b.state.pos
        prow.append((i, float(x), float(y), float(z), float(b.shape.radius), rig.material_names[b.material.id],
                     owner[i]))
    write_csv_atomic(os.path.join(outdir, "particles.csv"),
                     ("id", "x", "y", "z", "radius", "material", "clump_id"), prow)
    brow = []
    for a, b_, fn, fs in rig.bonds:
        pa, pb = O.bodies[a].state.pos, O.bodies[b_].state.pos
        brow.append((a, b_, float(pa[0]), float(pa[1]), float(pa[2]), float(pb[0]), float(pb[1]), float(pb[2]),
                     int((a, b_) in rig.alive), fn, fs))
    write_csv_atomic(os.path.join(outdir, "bonds.csv"),
                     ("id1", "id2", "x1", "y1", "z1", "x2", "y2", "z2", "intact", "fn_max_N", "fs_max_N"), brow)


def run(params, outdir, log):
    from yade import O
    t_wall = time.time()
    p = read_parameters(params)
    ids, model = prepare(params)
    bonds_mech = model.mechanism("compaction_bonds")
    if bonds_mech is None:
        raise ValueError("contact_model.mechanisms must list 'compaction_bonds' for the mat")

    relax = model.mechanism("hold_relaxation")
    if relax is not None:
        relax.freeze_clock()       # no relaxation while the mat settles and is pressed
    rig = fill(params, p, ids, model, log)
    press(rig, p)
    hold_forces = hold(rig, p, relax, model.mechanism("consolidation_adhesion"))
    bond(rig, p, bonds_mech, hold_forces)
    unload(rig, p)
    eject(rig, p)
    bend(rig, p)

    write_tables(rig, outdir)
    res = rig.result
    write_json_atomic(os.path.join(outdir, "result.json"), {
        **res, "test": "bending", "seed": p.seed, "steps_total": rig.steps_compaction + O.iter,
        "simulated_time_bonded_s": O.time, "wall_time_s": time.time() - t_wall})
    log(f"done: strength {res['bending_strength_Pa']:.4g} Pa at {res['peak_displacement_m'] * 1e3:.2f} mm "
        f"(F {res['peak_force_N']:.4g} N), {res['bonds_broken_in_bending']} bonds broken, {O.iter} steps, "
        f"{time.time() - t_wall:.1f} s wall")


if __name__ == "__main__":
    main_guard(run)
