"""Throughput of one packing under several engine lists, for benchmarks/repose_throughput.py.

From a saved state (the settled sample), each variant runs the same number of steps and reports
sphere-steps per second; the ratios in one process on one packing are what the benchmark prints.
"""
import time


def _variants(model, gravity):
    from yade import (Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
                      Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack)
    from .engines import standard_engines

    def swap(ip2, law):
        eng = standard_engines(model, gravity=gravity)
        eng[2].physDispatcher.functors = [ip2]
        eng[2].lawDispatcher.functors = [law]
        return eng

    return {
        "bare loop, same Mindlin law (adhesion + rolling moment)": lambda: standard_engines(model, gravity=gravity),
        "Mindlin + adhesion, no rolling moment": lambda: swap(
            model.ip2(), Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=True, includeMoment=False)),
        "Mindlin, no adhesion, no moment": lambda: swap(
            model.ip2(), Law2_ScGeom_MindlinPhys_Mindlin(includeAdhesion=False, includeMoment=False)),
        "linear Cundall-Strack (no Hertz, for scale)": lambda: swap(
            Ip2_FrictMat_FrictMat_FrictPhys(), Law2_ScGeom_FrictPhys_CundallStrack()),
    }


def measure(model, full_engines, n_steps, gravity):
    from yade import O
    n_spheres = sum(1 for b in O.bodies if b is not None and type(b.shape).__name__ == "Sphere")
    O.saveTmp("demcal_bench")
    out = {"n_spheres": n_spheres, "steps": n_steps, "variants": {}}
    runs = {"demcal repose engines (law + pair updater + watchdog)": lambda: full_engines}
    runs.update(_variants(model, gravity))
    for name, make in runs.items():
        O.loadTmp("demcal_bench")
        O.interactions.clear()           # contacts re-form with this variant's Ip2
        O.engines = make()
        O.run(20, True)                  # let the collider and contacts re-form
        t0 = time.perf_counter()
        O.run(n_steps, True)
        dt = time.perf_counter() - t0
        out["variants"][name] = {"seconds": dt, "sphere_steps_per_s": n_spheres * n_steps / dt}
    O.loadTmp("demcal_bench")
    O.engines = full_engines
    return out
