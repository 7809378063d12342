"""The engine list every test shares: collider, interaction loop, integrator.

With only a contact model it is the Hertz-Mindlin scene of all tests. A scene with another law (the
bonded mat of the bending test) passes its own `functors` (Ip2, Law2), `damping`, and the sphere
Bo1/Ig2 instances it needs to change later (`sphere_aabb`, `sphere_geom`); the list is otherwise
the same.
"""


def standard_engines(contact_model=None, gravity=(0, 0, -9.81), extra_after=(), *, functors=None,
                     sphere_aabb=None, sphere_geom=None, damping=0.0):
    from yade import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Facet_Aabb,
                      Bo1_Wall_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom,
                      Ig2_Facet_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, NewtonIntegrator)
    ip2, law = functors if functors is not None else (contact_model.ip2(), contact_model.law())
    return [
        ForceResetter(),
        InsertionSortCollider([sphere_aabb if sphere_aabb is not None else Bo1_Sphere_Aabb(),
                               Bo1_Facet_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop(
            [sphere_geom if sphere_geom is not None else Ig2_Sphere_Sphere_ScGeom(),
             Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
            [ip2],
            [law],
        ),
        # mechanisms that add forces of their own (capillary bridges) act here, before the
        # integrator reads the forces
        *(contact_model.force_engines() if contact_model is not None else ()),
        # default: no numerical damping, all dissipation comes from the contact law, as in EDEM
        NewtonIntegrator(gravity=gravity, damping=damping, label="newton"),
        *extra_after,
    ]
