"""The settled packing the throughput benchmark times, written out so that another engine
(benchmarks/liggghts_bench.py) can time the very same state: every sphere (position, radius,
material, clump, velocity), the floor and cylinder as they stand, the time step, the collider's
Verlet distance and the material and pair parameters of the run. Plain JSON; no YADE needed to read it.
"""
from .io import write_json_atomic


def verlet_distance():
    """The collider's Verlet distance in metres (YADE: a negative value means |v| x min radius)."""
    from yade import O, Sphere
    collider = next(e for e in O.engines if type(e).__name__ == "InsertionSortCollider")
    v = float(collider.verletDist)
    if v < 0:
        r_min = min(b.shape.radius for b in O.bodies if b is not None and isinstance(b.shape, Sphere))
        v = abs(v) * r_min
    return v


def write_timed_state(path, params, material_names, geometry, steps):
    """`geometry`: the walls as placed (floor height, cylinder radius, height, segments, velocity)."""
    from yade import O, Sphere
    spheres = []
    for b in O.bodies:
        if b is None or not isinstance(b.shape, Sphere):
            continue
        s = b.state   # YADE keeps clump members' vel/angVel equal to their clump's rigid motion
        spheres.append({
            "id": b.id, "x": float(s.pos[0]), "y": float(s.pos[1]), "z": float(s.pos[2]),
            "radius": float(b.shape.radius), "material": material_names[b.material.id],
            "clump_id": b.clumpId if b.isClumpMember else -1,
            "vel": [float(c) for c in s.vel], "ang_vel": [float(c) for c in s.angVel],
        })
    write_json_atomic(path, {
        "steps": int(steps), "dt_s": float(O.dt), "gravity_m_s2": float(params["gravity"]),
        "time_s": float(O.time), "verlet_distance_m": verlet_distance(),
        "materials": params["materials"], "wall_materials": params["wall_materials"],
        "pairs": params["pairs"], "contact_model": params["contact_model"],
        "geometry": geometry, "spheres": spheres,
    })
