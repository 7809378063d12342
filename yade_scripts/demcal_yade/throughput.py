"""Throughput of one packing under several engine lists, for benchmarks/repose_throughput.py.

From a saved state (the settled sample), each variant runs the same number of steps and reports
sphere-steps per second; the ratios in one process on one packing are what the benchmark prints.
Our engines' time is also split per engine (O.timingEnabled) to show what the Python side costs.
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


def _timed_run(make, n_steps, model):
    from yade import O
    O.loadTmp("demcal_bench")
    O.interactions.clear()           # contacts re-form with this variant's Ip2
    if model.updater is not None:
        model.updater.reset()        # iteration numbers repeat: its next pass must see them all
    O.engines = make()
    O.run(20, True)                  # let the collider and contacts re-form
    t0 = time.perf_counter()
    O.run(n_steps, True)
    return time.perf_counter() - t0


def _engine_shares(make, n_steps, model):
    """Share of the step time per engine (YADE's O.timingEnabled), in a separate untimed run:
    timing itself costs a little, so the throughput figures come from runs without it."""
    from yade import O
    O.timingEnabled = True
    try:
        _timed_run(make, n_steps, model)
        times = {}
        for e in O.engines:
            name = e.label or type(e).__name__
            times[name] = times.get(name, 0.0) + float(e.execTime)
    finally:
        O.timingEnabled = False
    total = sum(times.values()) or 1.0
    return {name: t / total for name, t in times.items()}


def measure(model, full_engines, n_steps, gravity, rounds=3):
    """Each variant `rounds` times, interleaved, best time kept: another job on the same core only
    ever slows a run down, so the fastest of a few is the least disturbed (and order bias cancels)."""
    from yade import O
    n_spheres = sum(1 for b in O.bodies if b is not None and type(b.shape).__name__ == "Sphere")
    O.saveTmp("demcal_bench")
    out = {"n_spheres": n_spheres, "steps": n_steps, "rounds": rounds, "variants": {}}
    runs = {"demcal repose engines (law + pair updater + watchdog)": lambda: full_engines}
    runs.update(_variants(model, gravity))
    times = {name: [] for name in runs}
    for _ in range(rounds):
        for name, make in runs.items():
            times[name].append(_timed_run(make, n_steps, model))
    for name, ts in times.items():
        out["variants"][name] = {"seconds": min(ts), "seconds_all": ts,
                                 "sphere_steps_per_s": n_spheres * n_steps / min(ts)}
    out["engine_shares_ours"] = _engine_shares(lambda: full_engines, n_steps, model)
    O.loadTmp("demcal_bench")
    O.engines = full_engines
    if model.updater is not None:
        model.updater.reset()
    return out
