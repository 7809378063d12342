"""Two-body / few-body probes of the candidate mechanisms (run in Debian's python3 + libyade).

    python3 mechanism_probe.py PARAMS.json OUTDIR

`probe.kind` chooses the experiment (the mechanisms themselves come from
params['contact_model']['mechanisms'], as in every run):
  capillary       two spheres approach to just within the rupture distance (no bridge yet), touch,
                  then are pulled apart at constant speed: force against separation, rupture
  consolidation   a sphere pair pressed to several overlaps, each time pulled off slowly: the
                  pull-off force against the largest overlap reached
  hold            a pair pressed to an overlap and held still, then unloaded: normal force vs time
  bonded_pair     a two-sphere lump pulled apart: force up to the bond strength, then break;
                  pushed together again: what the new contact is
  lumps           a few lumps and free spheres poured on a floor: lump sizes over intact bonds
  clump_shape     the particle_shape templates appended as YADE clumps: volume and aspect ratio
  cost            many isolated touching pairs: seconds per step with and without the mechanisms
"""
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before yade loads OpenMP: idle threads spin otherwise
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from demcal_yade.io import main_guard, write_json_atomic, SimulationFailed  # noqa: E402
from demcal_yade.scene import prepare, set_time_step  # noqa: E402
from demcal_yade.engines import standard_engines  # noqa: E402
from demcal_yade.loop import run_until  # noqa: E402


def _pair_of_spheres(ids, material, r, gap, blocked=True):
    from yade import O, utils
    s1 = O.bodies.append(utils.sphere((0, 0, 0), r, material=ids[material]))
    s2 = O.bodies.append(utils.sphere((2 * r + gap, 0, 0), r, material=ids[material]))
    if blocked:
        for b in (s1, s2):
            O.bodies[b].state.blockedDOFs = "xyzXYZ"
    return s1, s2


def _recorder(fn, period=1):
    """A PyRunner after the integrator calling fn() (forces of the step are still readable)."""
    import __main__
    from yade import O, PyRunner
    __main__._demcal_probe_record = fn
    O.engines = O.engines + [PyRunner(command="_demcal_probe_record()", iterPeriod=period)]


def _setup(params, watch_fn):
    from yade import O
    p = params["probe"]
    ids, model = prepare(params)
    bodies = watch_fn(ids, model)
    O.engines = standard_engines(model, gravity=tuple(p.get("gravity", (0, 0, 0))),
                                 extra_after=model.engines(bodies))
    set_time_step(p.get("dt_safety", 0.2))
    return ids, model, bodies


def probe_capillary(params, outdir, log):
    from yade import O
    p = params["probe"]
    r = float(p["radius"])
    mat = p["material"]
    start_gap = float(p["start_gap"])
    ids, model, (s1, s2) = _setup(params, lambda ids, m: _pair_of_spheres(ids, mat, r, start_gap))
    cap = model.mechanism("capillary_bridges")
    curve = []
    _recorder(lambda: curve.append(((O.bodies[s2].state.pos - O.bodies[s1].state.pos).norm() - 2 * r,
                                    float(O.forces.f(s1)[0]), len(cap.bridges))))
    v = float(p["speed"])
    b1 = O.bodies[s1]
    b1.state.vel = (v, 0, 0)
    # approach: within the rupture distance but not touching, no bridge may form
    O.run(int(0.5 * start_gap / v / O.dt), True)
    approach = list(curve)
    # touch, then pull apart past the rupture distance
    run_until(lambda: curve[-1][0] < -float(p["press_overlap"]) * r, max_steps=10_000_000, check_every=1)
    b1.state.vel = (-v, 0, 0)
    n_touch = len(curve)
    run_until(lambda: not cap.bridges and curve[-1][0] > 0, max_steps=10_000_000, check_every=1)
    O.run(20, True)
    b = O.bodies
    from demcal_yade.contact.capillary_bridges import derjaguin_radius, rupture_distance
    v_b = cap.volume(b[s1], b[s2])
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "capillary", "approach_max_force_N": max(abs(c[1]) for c in approach),
        "approach_min_gap_m": min(c[0] for c in approach),
        "pull_separation_m": [c[0] for c in curve[n_touch:]],
        "pull_force_N": [c[1] for c in curve[n_touch:]],
        "pull_bridges": [c[2] for c in curve[n_touch:]],
        "radius_derjaguin": derjaguin_radius(r, r), "bridge_volume": v_b,
        "rupture_distance_m": rupture_distance(v_b, cap.theta), "surface_tension": cap.gamma,
        "contact_angle_rad": cap.theta, "law": cap.law, "ruptured": cap.ruptured, "dt": O.dt,
        "pair": [s1, s2]})


def _press_and_pull(s1, press, fast, slow, record):
    """Press body s1 onto its neighbour to overlap `press` (m), pull back fast to 30 % of it,
    then slowly until the contact breaks. Returns (largest overlap, most tensile force)."""
    from yade import O
    body = O.bodies[s1]
    overlap = lambda: max((i.geom.penetrationDepth for i in O.interactions if i.isReal), default=-1.0)
    body.state.vel = (fast, 0, 0)
    if not run_until(lambda: overlap() >= press, max_steps=10_000_000, check_every=1):
        raise SimulationFailed("never reached the press overlap")
    dmax = overlap()
    body.state.vel = (-fast, 0, 0)
    run_until(lambda: overlap() < 0.3 * press, max_steps=10_000_000, check_every=1)
    body.state.vel = (-slow, 0, 0)
    record.clear()
    if not run_until(lambda: not any(i.isReal for i in O.interactions), max_steps=10_000_000, check_every=5):
        raise SimulationFailed("contact never broke")
    body.state.vel = (0, 0, 0)
    return dmax, -min(record)


def probe_consolidation(params, outdir, log):
    from yade import O
    p = params["probe"]
    r = float(p["radius"])
    ids, model, (s1, s2) = _setup(params, lambda ids, m: _pair_of_spheres(ids, p["material"], r, 0.0))
    forces = []
    _recorder(lambda: forces.append(-float(O.forces.f(s1)[0])))
    out = []
    for frac in p["press_overlaps"]:
        dmax, f_po = _press_and_pull(s1, float(frac) * r, float(p["speed"]), float(p["pull_speed"]), forces)
        out.append({"delta_max_m": dmax, "pull_off_N": f_po})
        log(f"delta_max {dmax:.4e} m: pull-off {f_po:.5e} N")
    mech = model.mechanism("consolidation_adhesion")
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "consolidation", "runs": out, "growth": mech.growth, "cap": mech.cap, "dt": O.dt})


def probe_hold(params, outdir, log):
    from yade import O
    p = params["probe"]
    r = float(p["radius"])
    ids, model, (s1, s2) = _setup(params, lambda ids, m: _pair_of_spheres(ids, p["material"], r, 0.0))
    mech = model.mechanism("hold_relaxation")
    press, v = float(p["press_overlap"]) * r, float(p["speed"])
    n_press = int(press / v / O.dt)
    mech.start_time = O.time + n_press * O.dt      # relax from the start of the hold only
    curve = []

    def record():
        ints = [i for i in O.interactions if i.isReal]
        curve.append((O.time, ints[0].geom.penetrationDepth if ints else -1.0,
                      float(ints[0].phys.kno) if ints else 0.0,
                      -float(O.forces.f(s1)[0])))   # signed: > 0 repulsive
    _recorder(record, period=int(p.get("record_every", 10)))
    body = O.bodies[s1]
    body.state.vel = (v, 0, 0)
    O.run(n_press, True)
    body.state.vel = (0, 0, 0)
    t_hold = O.time
    adhesion = float([i for i in O.interactions if i.isReal][0].phys.adhesionForce)
    n0 = len(curve)
    O.run(int(float(p["hold_time"]) / O.dt), True)
    hold = curve[n0:]
    n1 = len(curve)
    body.state.vel = (-v, 0, 0)
    run_until(lambda: not any(i.isReal for i in O.interactions), max_steps=10_000_000, check_every=5)
    unload = curve[n1:]
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "hold", "hold_start_s": t_hold, "alpha": mech.alpha, "tau": mech.tau,
        "hold_time_s": [c[0] for c in hold], "hold_overlap_m": [c[1] for c in hold],
        "hold_kno": [c[2] for c in hold], "hold_force_N": [c[3] for c in hold],
        "adhesion_N": adhesion,
        "unload_force_N": [c[3] for c in unload], "dt": O.dt})


def _lump_scene(params):
    """prepare + twin materials; returns (ids, model, agglomerates mechanism)."""
    ids, model = prepare(params)
    mech = model.mechanism("agglomerates")
    mech.create_twin_materials(params["materials"])
    return ids, model, mech


def probe_bonded_pair(params, outdir, log):
    import numpy as np
    from yade import O
    p = params["probe"]
    r = float(p["radius"])
    ids, model, mech = _lump_scene(params)
    lump = mech.add_lump((0, 0, 0), [r, r], p["material"], np.random.default_rng(1))
    for b in lump:
        O.bodies[b].state.blockedDOFs = "xyzXYZ"
    O.engines = standard_engines(model, gravity=(0, 0, 0), extra_after=model.engines(lump))
    mech.install_functors(O.engines)
    set_time_step(p.get("dt_safety", 0.2))
    O.step()
    n_bonds = mech.bond()
    a, b = lump
    n = O.bodies[b].state.pos - O.bodies[a].state.pos
    n = n / n.norm()
    curve = []
    _recorder(lambda: curve.append((-float(O.forces.f(b).dot(n)),
                                    len(mech.intact_bonds()))))   # tension > 0: b pulled back towards a
    O.bodies[b].state.vel = n * float(p["pull_speed"])
    if not run_until(lambda: not mech.intact_bonds(), max_steps=10_000_000, check_every=1):
        raise SimulationFailed("bond never broke")
    O.run(int(5 * r * 0.01 / float(p["pull_speed"]) / O.dt) + 10, True)
    after_break = curve[-1][0]
    # push back into contact: the new contact must be the calibrated Hertz-Mindlin one
    O.bodies[b].state.vel = -n * float(p["pull_speed"]) * 10
    run_until(lambda: any(i.isReal and i.geom.penetrationDepth > 1e-3 * r for i in O.interactions),
              max_steps=10_000_000, check_every=1)
    new_phys = [type(i.phys).__name__ for i in O.interactions if i.isReal]
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "bonded_pair", "bonds": n_bonds, "bond_strength_N": mech.strength,
        "max_tensile_N": max(c[0] for c in curve), "force_after_break_N": after_break,
        "new_contact_phys": new_phys, "dt": O.dt})


def probe_lumps(params, outdir, log):
    import numpy as np
    from yade import O, utils
    from demcal_yade.clusters import clusters
    from demcal_yade.contact.agglomerates import lump_count
    p = params["probe"]
    r = float(p["radius"])
    ids, model, mech = _lump_scene(params)
    rng = np.random.default_rng(int(params.get("seed", 0)))
    floor = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=ids[p["wall_material"]]))
    spacing = 6 * r * mech.size ** (1 / 3)
    free = []
    n_lumps = int(p["n_lumps"])
    for k in range(n_lumps + int(p["n_free"])):
        centre = ((k % 4) * spacing, (k // 4) * spacing, float(p["drop_height"]))
        radii = rng.uniform(0.8 * r, 1.2 * r, size=mech.size)
        if k < n_lumps:
            mech.add_lump(centre, radii, p["material"], rng)
        else:
            free.append(O.bodies.append(utils.sphere(centre, float(radii[0]), material=ids[p["material"]])))
    spheres = [b.id for b in O.bodies if b.id != floor]
    O.engines = standard_engines(model, gravity=(0, 0, -9.81), extra_after=model.engines(spheres + [floor]))
    mech.install_functors(O.engines)
    set_time_step(p.get("dt_safety", 0.2))
    O.step()
    n_bonds = mech.bond()
    O.run(int(float(p["settle_time"]) / O.dt), True)
    alive = mech.intact_bonds()
    member_of = {i: n for n, lump in enumerate(mech.lumps) for i in lump}
    cross = [(a, b) for a, b in alive if member_of.get(a) != member_of.get(b)]
    phys_between = sorted({type(i.phys).__name__ for i in O.interactions
                           if i.isReal and member_of.get(i.id1, -1) != member_of.get(i.id2, -2)})
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "lumps", "lump_size": mech.size, "n_lumps": len(mech.lumps),
        "members_per_lump": [len(l) for l in mech.lumps], "bonds": n_bonds, "intact_bonds": len(alive),
        "cluster_sizes": clusters([[s] for s in spheres], alive), "bonds_across_lumps": len(cross),
        "phys_between_lumps": phys_between,
        "max_height_m": max(O.bodies[s].state.pos[2] for s in spheres),
        "lump_count_rule": [[n, mech.size, mech.fraction, lump_count(n, mech.size, mech.fraction)]
                            for n in (100, 456, 1330)]})


def probe_clump_shape(params, outdir, log):
    import numpy as np
    from yade import O, utils
    from demcal_yade.contact import particle_shape as ps
    p = params["probe"]
    original = {k: dict(v) for k, v in params["particles"].items()}
    ids, model = prepare(params)              # reshapes params['particles']
    out = {}
    for name, shaped in sorted(params["particles"].items()):
        orig = original[name]
        if orig["shape"] == "sphere":
            target = ps.mean_sphere_volume(orig["radius_min"], orig["radius_max"])
        else:
            t = np.asarray(orig["spheres"])
            axis, c = ps.collinear_axis(t)
            target = ps.union_volume((t[:, :3] - c) @ axis, t[:, 3])
        spheres = shaped["spheres"] if shaped["shape"] == "clump" else [[0, 0, 0, shaped["radius_min"]]]
        members = [utils.sphere(tuple(s[:3]), s[3], material=ids[name]) for s in spheres]
        if len(members) > 1:
            cid, mids = O.bodies.appendClumped(members, discretization=int(p.get("discretization", 20)))
            mass = O.bodies[cid].state.mass
        else:
            mids = [O.bodies.append(members[0])]
            mass = O.bodies[mids[0]].state.mass
        pos = np.array([list(O.bodies[i].state.pos) for i in mids])
        rad = np.array([O.bodies[i].shape.radius for i in mids])
        axis, c = ps.collinear_axis(np.column_stack([pos, rad]))
        x = (pos - c) @ axis
        out[name] = {"target_volume_m3": target, "yade_volume_m3": mass / params["materials"][name]["density"],
                     "aspect_ratio_measured": ps.aspect_ratio(x, rad), "members": len(mids),
                     "aspect_ratio_set": float((model.mechanism("particle_shape").settings.get("aspect_ratio") or {}).get(name, float("nan")))}
    write_json_atomic(os.path.join(outdir, "result.json"), {"kind": "clump_shape", "materials": out})


def probe_cost(params, outdir, log):
    """Isolated touching pairs along y; seconds per step with the mechanisms of the params and
    with the base model alone (the mechanisms under test removed)."""
    from yade import O, utils
    p = params["probe"]
    r, n_pairs, n_steps = float(p["radius"]), int(p["n_pairs"]), int(p["steps"])
    timings = {}
    mechanisms = params["contact_model"]["mechanisms"]
    tested = set(p["tested"])
    for variant in ("base", "with"):
        params["contact_model"]["mechanisms"] = [m for m in mechanisms if variant == "with" or
                                                 (m if isinstance(m, str) else m["name"]) not in tested]
        ids, model = prepare(params)
        bodies = []
        for k in range(n_pairs):
            for x in (0.0, 2 * r * (1 - 0.002)):
                b = O.bodies.append(utils.sphere((x, 4 * r * k, 0), r, material=ids[p["material"]]))
                O.bodies[b].state.blockedDOFs = "xyzXYZ"
                bodies.append(b)
        O.engines = standard_engines(model, gravity=(0, 0, 0), extra_after=model.engines(bodies))
        set_time_step(0.2)
        O.run(20, True)
        t0 = time.perf_counter()
        O.run(n_steps, True)
        timings[variant] = (time.perf_counter() - t0) / n_steps
        contacts = sum(1 for i in O.interactions if i.isReal)
    params["contact_model"]["mechanisms"] = mechanisms
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "cost", "contacts": contacts, "s_per_step_base": timings["base"],
        "s_per_step_with": timings["with"],
        "us_per_contact_step": 1e6 * (timings["with"] - timings["base"]) / contacts})


PROBES = {"capillary": probe_capillary, "consolidation": probe_consolidation, "hold": probe_hold,
          "bonded_pair": probe_bonded_pair, "lumps": probe_lumps, "clump_shape": probe_clump_shape,
          "cost": probe_cost}


def main(params, outdir, log):
    PROBES[params["probe"]["kind"]](params, outdir, log)


if __name__ == "__main__":
    main_guard(main)
