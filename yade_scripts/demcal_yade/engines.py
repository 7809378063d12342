"""The engine list every test shares: collider, Hertz-Mindlin interaction loop, integrator."""


def standard_engines(contact_model, gravity=(0, 0, -9.81), extra_after=()):
    from yade import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Facet_Aabb,
                      Bo1_Wall_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom,
                      Ig2_Facet_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, NewtonIntegrator)
    return [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb(), Bo1_Wall_Aabb()]),
        InteractionLoop(
            [Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
            [contact_model.ip2()],
            [contact_model.law()],
        ),
        # no numerical damping: all dissipation comes from the contact law, as in EDEM
        NewtonIntegrator(gravity=gravity, damping=0.0, label="newton"),
        *extra_after,
    ]
