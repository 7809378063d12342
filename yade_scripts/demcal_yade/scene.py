"""Helpers to start a scene from a parameter set: materials, pair checks, contact model, dt."""
from .contact import ContactModel, _load_all, _REGISTRY
from .materials import create_materials
from .pairs import check_pairs


def prepare(params):
    """Reset YADE, create materials and the contact model. Returns (material_ids, ContactModel)."""
    from yade import O
    O.reset()
    walls = params["wall_materials"]
    particle_mats = [m for m in params["materials"] if m not in walls]
    _load_all()
    fields = set()
    for entry in params["contact_model"]["mechanisms"]:
        name = entry if isinstance(entry, str) else entry["name"]
        if name in _REGISTRY:
            fields.update(_REGISTRY[name].pair_fields)
    check_pairs(params["pairs"], particle_mats, walls, fields)
    ids = create_materials(params["materials"])
    model = ContactModel(params, ids, wall_materials=walls)
    shape = model.mechanism("particle_shape")
    if shape is not None:
        # reshape the templates before any script builds its packing from params["particles"]
        params["particles"] = shape.shaped_particles(params["particles"])
    return ids, model


def set_time_step(safety):
    """dt = safety x P-wave critical step of the spheres (Hertz: a conservative estimate)."""
    from yade import O, utils
    O.dt = float(safety) * utils.PWaveTimeStep()
    return O.dt
