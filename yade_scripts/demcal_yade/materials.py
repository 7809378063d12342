"""YADE materials from the parameter JSON: one FrictMat per named material (particles and walls)."""


def create_materials(materials: dict):
    """Append a FrictMat per material; return {name: material id}. Friction is per pair (Ip2)."""
    from yade import O, FrictMat
    ids = {}
    for name in sorted(materials):
        m = materials[name]
        ids[name] = O.materials.append(FrictMat(
            young=float(m["young_modulus"]), poisson=float(m["poisson_ratio"]),
            density=float(m["density"]), frictionAngle=0.0, label=name))
    return ids
