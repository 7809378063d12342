"""Two-body probes of the contact model, one pair at a time (run in Debian's python3 + libyade).

    python3 contact_probe.py PARAMS.json OUTDIR

`probe.kind` chooses the experiment; all parameters come from PARAMS.json:
  restitution   two bodies collide head-on without gravity; e = -v_rel,after / v_rel,before
  pull_off      one sphere is pressed onto the other body, then pulled off at constant slow speed;
                records the normal force-overlap curve and its most tensile force
  rolling       a sphere set rolling on a plate of the pair's other material stops after s;
                a constant rolling torque mu_r*m*g*R predicts s = 7 v0^2 / (10 mu_r g)
  pair_snapshot one resting contact of every pair at once; dumps each contact's properties
A pair 'A-B' whose B is a wall material is probed against a flat facet/wall of B.
"""
import os
import sys

os.environ.setdefault("OMP_NUM_THREADS", "1")  # before yade loads OpenMP: idle threads spin otherwise
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from demcal_yade.io import main_guard, write_json_atomic, SimulationFailed  # noqa: E402
from demcal_yade.scene import prepare, set_time_step  # noqa: E402
from demcal_yade.engines import standard_engines  # noqa: E402
from demcal_yade.loop import run_until  # noqa: E402


def _bodies_for_pair(pair, ids, walls, radius, gap, y=0.0, plate=False):
    """Body 1 of material A at x=0; body 2 of material B at +x (sphere) or a plane at x>R."""
    from yade import O, utils
    a, b = pair.split("-")
    if a in walls:
        a, b = b, a
    s1 = O.bodies.append(utils.sphere((0, y, 0), radius, material=ids[a]))
    if b in walls or plate:
        # one triangle whose interior holds the contact point (on a shared edge of two facets
        # the sphere would touch both and feel twice the stiffness and damping)
        h = 6 * radius
        x = radius + gap
        f = utils.facet([(x, y - h, -h), (x, y + h, -h), (x, y, 2 * h)], material=ids[b])
        return s1, [O.bodies.append(f)], a, b
    s2 = O.bodies.append(utils.sphere((2 * radius + gap, y, 0), radius, material=ids[b]))
    return s1, [s2], a, b


def probe_restitution(params, outdir, log):
    from yade import O
    p = params["probe"]
    ids, model = prepare(params)
    walls = params["wall_materials"]
    r, v = float(p["radius"]), float(p["speed"])
    s1, others, a, b = _bodies_for_pair(p["pair"], ids, walls, r, gap=0.05 * r)
    wall = O.bodies[others[0]].shape.__class__.__name__ == "Facet"
    O.engines = standard_engines(model, gravity=(0, 0, 0), extra_after=model.engines([s1] + others))
    set_time_step(p.get("dt_safety", 0.2))
    if wall:
        O.bodies[s1].state.vel = (v, 0, 0)
    else:
        O.bodies[s1].state.vel = (v / 2, 0, 0)
        O.bodies[others[0]].state.vel = (-v / 2, 0, 0)
    rel = lambda: O.bodies[s1].state.vel[0] - (0 if wall else O.bodies[others[0]].state.vel[0])
    v_before = rel()
    # done once the bodies move apart and no longer touch (a collision may fit in one chunk)
    apart = lambda: rel() * v_before < 0 and not any(i.isReal for i in O.interactions)
    if not run_until(apart, max_steps=10_000_000, check_every=20):
        raise SimulationFailed("bodies did not separate")
    e = -rel() / v_before
    log(f"{p['pair']}: e = {e:.5f} (set {params['pairs'][p['pair']]['restitution']})")
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "restitution", "pair": p["pair"], "restitution_measured": e,
        "restitution_set": params["pairs"][p["pair"]]["restitution"], "dt": O.dt})


def probe_pull_off(params, outdir, log):
    from yade import O, PyRunner
    import __main__
    p = params["probe"]
    ids, model = prepare(params)
    walls = params["wall_materials"]
    r = float(p["radius"])
    s1, others, a, b = _bodies_for_pair(p["pair"], ids, walls, r, gap=0.0)
    for bid in [s1] + others:
        O.bodies[bid].state.blockedDOFs = "xyzXYZ"
    O.engines = standard_engines(model, gravity=(0, 0, 0), extra_after=model.engines([s1] + others))
    set_time_step(p.get("dt_safety", 0.2))
    speed = float(p["pull_speed"])
    press = float(p["press_overlap"]) * r
    curve = []
    pulling = [False]

    def record():
        if not pulling[0]:
            return  # the press-in phase is not part of the pull-off curve
        ints = [i for i in O.interactions if i.isReal]
        if ints:
            i = ints[0]
            # force on sphere 1 along +x, i.e. towards the other body: > 0 is attraction, so
            # -f is the normal force with the usual sign (repulsive > 0)
            curve.append((i.geom.penetrationDepth, -float(O.forces.f(s1)[0])))

    __main__._demcal_record = record
    O.engines = O.engines + [PyRunner(command="_demcal_record()", iterPeriod=1)]
    # press in and pull back fast, then slow for the last 30 % of the overlap, where the contact
    # breaks: the viscous force (~ speed) would otherwise add to the measured pull-off
    body = O.bodies[s1]
    fast = 10 * speed
    body.state.vel = (fast, 0, 0)
    O.run(max(1, int(press / fast / O.dt)), True)
    body.state.vel = (-fast, 0, 0)
    pulling[0] = True
    overlap = lambda: max((i.geom.penetrationDepth for i in O.interactions if i.isReal), default=-1.0)
    run_until(lambda: overlap() < 0.3 * press, max_steps=int(10 * press / fast / O.dt), check_every=5)
    body.state.vel = (-speed, 0, 0)
    broken = lambda: not any(i.isReal for i in O.interactions)
    if not run_until(broken, max_steps=int(10 * press / speed / O.dt), check_every=20):
        raise SimulationFailed("contact never broke")
    f_min = min(f for _, f in curve)
    log(f"{p['pair']}: most tensile force {f_min:.6e} N")
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "pull_off", "pair": p["pair"], "pull_off_force_N": -f_min,
        "surface_energy": params["pairs"][p["pair"]]["surface_energy"], "radius": r,
        "wall": b in walls, "curve_overlap_m": [c[0] for c in curve],
        "curve_force_N": [c[1] for c in curve], "dt": O.dt})


def probe_rolling(params, outdir, log):
    from yade import O, utils
    p = params["probe"]
    ids, model = prepare(params)
    r, v0, g = float(p["radius"]), float(p["speed"]), 9.81
    a, b = p["pair"].split("-")
    walls = params["wall_materials"]
    if a in walls:
        a, b = b, a
    plate_mat = b if b != a or b in walls else b
    plate = O.bodies.append(utils.wall((0, 0, 0), axis=2, material=ids[plate_mat]))
    s = O.bodies.append(utils.sphere((0, 0, r), r, material=ids[a]))
    O.engines = standard_engines(model, gravity=(0, 0, -g), extra_after=model.engines([s, plate]))
    set_time_step(p.get("dt_safety", 0.2))
    O.run(int(float(p.get("settle_time", 0.05)) / O.dt), True)   # come to rest on the plate
    st = O.bodies[s].state
    st.vel = (v0, 0, 0)
    st.angVel = (0, v0 / r, 0)
    x0 = st.pos[0]
    t_max = 3 * 7 * v0 / (5 * float(params["pairs"][p["pair"]]["rolling_friction"]) * g)
    n_max = int(t_max / O.dt)
    if not run_until(lambda: st.vel[0] <= 0, max_steps=n_max, check_every=10):
        raise SimulationFailed("sphere never stopped")
    dist = st.pos[0] - x0
    mu_r = float(params["pairs"][p["pair"]]["rolling_friction"])
    predicted = 7 * v0 ** 2 / (10 * mu_r * g)
    log(f"{p['pair']}: stopped after {dist:.6e} m, constant-torque prediction {predicted:.6e} m")
    write_json_atomic(os.path.join(outdir, "result.json"), {
        "kind": "rolling", "pair": p["pair"], "stop_distance_m": dist,
        "predicted_stop_distance_m": predicted, "rolling_friction": mu_r, "dt": O.dt})


def probe_pair_snapshot(params, outdir, log):
    from yade import O
    ids, model = prepare(params)
    walls = params["wall_materials"]
    r = float(params["probe"]["radius"])
    watch = []
    placed = {}
    for k, pair in enumerate(sorted(params["pairs"])):
        s1, others, a, b = _bodies_for_pair(pair, ids, walls, r, gap=-0.01 * r, y=20 * r * k)
        for bid in [s1] + others:
            O.bodies[bid].state.blockedDOFs = "xyzXYZ"
        watch += [s1] + others
        placed[pair] = (s1, others)
    O.engines = standard_engines(model, gravity=(0, 0, 0), extra_after=model.engines(watch))
    set_time_step(0.2)
    O.run(2 * model.update_period + 1, True)
    out = {}
    fields = ("adhesionForce", "maxBendPl", "betan", "betas", "tangensOfFrictionAngle", "kr", "kno")
    for pair, (s1, others) in placed.items():
        ints = [i for i in O.interactions.withBody(s1) if i.isReal]
        if len(ints) != 1:
            raise SimulationFailed(f"{pair}: expected one contact, found {len(ints)}")
        out[pair] = {f: float(getattr(ints[0].phys, f)) for f in fields}
    write_json_atomic(os.path.join(outdir, "result.json"), {"kind": "pair_snapshot", "contacts": out})


PROBES = {"restitution": probe_restitution, "pull_off": probe_pull_off,
          "rolling": probe_rolling, "pair_snapshot": probe_pair_snapshot}


def main(params, outdir, log):
    PROBES[params["probe"]["kind"]](params, outdir, log)


if __name__ == "__main__":
    main_guard(main)
