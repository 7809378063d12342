"""Time YADE's settled repose packing in LIGGGHTS 3.8 (the engine DEcalioc and ACCES users run).

    .venv/bin/python benchmarks/liggghts_bench.py TIMED_STATE.json [--keep DIR] [--liggghts PATH]

TIMED_STATE.json is what yade_scripts/repose.py writes in benchmark mode (see
benchmarks/repose_throughput.py, which calls `run_liggghts` here). The generator writes a data file
and fills benchmarks/liggghts_bench.in; LIGGGHTS runs serially (no mpirun, OMP_NUM_THREADS=1) for
the same number of steps as each YADE variant, after the same 20 untimed warm-up steps, and only
its run loop is timed ("Loop time of X on 1 procs for N steps with M atoms").

How YADE's parameters map to `pair_style gran model hertz tangential history cohesion sjkr
rolling_friction cdt` (the models are close, not identical):
  - Hertz normal, Mindlin tangential with history, Coulomb limit, restitution-based damping:
    youngsModulus, poissonsRatio per type; coefficientRestitution, coefficientFriction per pair.
  - Cohesion: sjkr is a different model from ours. Ours subtracts the constant JKR pull-off
    1.5 pi gamma R* while spheres overlap; sjkr pulls with k*A, A the spheres' intersection circle
    (~2 pi R* delta). k (J/m3) is chosen so that both attract equally at the overlap where our
    pull-off balances Hertz (our zero-load overlap): k = F_po / (2 pi R* delta_eq),
    delta_eq = (F_po / (4/3 E* sqrt R*))^(2/3), R* and E* from the mean radii of the two materials.
    Both then rest at the same overlap; sjkr is weaker when pressed less, stronger when pressed more.
  - Rolling: cdt's torque is rmu * Fn * R*; ours is mu_r * Fn * lever, lever = (r1+r2)/2 between
    spheres, r against a wall. So rmu = mu_r * lever / R* (x2 for equal spheres, x1 for walls).
    cdt has no elastic rolling spring (YADE's moment law has one); only the plastic torque matches.
  - Clumps: LIGGGHTS-PUBLIC 3.8 has no working multisphere, so RHB clump members are free spheres
    (their own material's density) that skip contacts with their siblings (molecule = clump,
    neigh_modify exclude molecule); they can drift apart, which a short timing run does not see.
  - Walls: the floor is the plane z = 0; the cylinder a true cylinder through the vertices of
    YADE's facet polygon (YADE's is 24 flat facets); both steel, the same contact model.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from string import Template

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "yade_scripts"))

from demcal_yade.jkr import effective_modulus, hertz_coefficient, pull_off_force  # noqa: E402
from demcal_yade.pairs import pair_key  # noqa: E402

LIGGGHTS = "/usr/bin/liggghts"
WARMUP_STEPS = 20   # as demcal_yade/throughput.py: contacts re-form before the timed steps
LOOP_RE = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
THERMO_RE = re.compile(r"^\s*(\d+)\s+(\d+)\s+([-\d.eE+]+|nan|inf)\s*$")


def atom_types(state):
    """{material: LIGGGHTS atom type}: particle materials (sorted), then the wall materials."""
    walls = list(state["wall_materials"])
    particles = sorted(m for m in state["materials"] if m not in walls)
    return {m: i + 1 for i, m in enumerate(particles + walls)}


def mean_radii(state):
    sums = {}
    for s in state["spheres"]:
        n, tot = sums.get(s["material"], (0, 0.0))
        sums[s["material"]] = (n + 1, tot + s["radius"])
    return {m: tot / n for m, (n, tot) in sums.items()}


def sjkr_energy_density(gamma, r_eff, e_eff):
    """k (J/m3): sjkr's k * 2 pi R* delta equals our JKR pull-off at our zero-load overlap."""
    if gamma <= 0:
        return 0.0
    f_po = pull_off_force(gamma, r_eff)
    delta_eq = (f_po / hertz_coefficient(r_eff, e_eff)) ** (2.0 / 3.0)
    return f_po / (2 * math.pi * r_eff * delta_eq)


def pair_tables(state):
    """Per-type-pair matrices (row-major lists) for the property/global fixes."""
    types = atom_types(state)
    names = sorted(types, key=types.get)
    walls = set(state["wall_materials"])
    mats, radii = state["materials"], mean_radii(state)
    tables = {k: [] for k in ("restitution", "friction", "rolling", "cohesion")}
    for a in names:
        for b in names:
            p = state["pairs"].get(pair_key(a, b))
            if p is None:   # wall-wall: never in contact, any valid value
                for k, v in (("restitution", 0.5), ("friction", 0.0), ("rolling", 0.0), ("cohesion", 0.0)):
                    tables[k].append(v)
                continue
            if a in walls or b in walls:   # sphere on a flat wall: R* = r, lever = r
                r = radii[b if a in walls else a]
                r_eff, lever = r, r
            else:
                ra, rb = radii[a], radii[b]
                r_eff, lever = ra * rb / (ra + rb), 0.5 * (ra + rb)
            e_eff = effective_modulus(float(mats[a]["young_modulus"]), float(mats[a]["poisson_ratio"]),
                                      float(mats[b]["young_modulus"]), float(mats[b]["poisson_ratio"]))
            tables["restitution"].append(float(p["restitution"]))
            tables["friction"].append(float(p["static_friction"]))
            tables["rolling"].append(float(p["rolling_friction"]) * lever / r_eff)
            tables["cohesion"].append(sjkr_energy_density(float(p["surface_energy"]), r_eff, e_eff))
    return tables


def write_data_file(state, path):
    """atom_style hybrid sphere molecular: id type x y z diameter density molecule, then velocities.
    Clumps get molecule ids 1..n_clumps (excluded from their siblings), free spheres their own."""
    types, mats = atom_types(state), state["materials"]
    spheres = state["spheres"]
    clumps = sorted({s["clump_id"] for s in spheres if s["clump_id"] >= 0})
    mol_of_clump = {c: i + 1 for i, c in enumerate(clumps)}
    top = max(s["z"] + s["radius"] for s in spheres)
    cyl = state["geometry"]["cylinder"]
    half = 1.5 * cyl["radius_m"]
    z_hi = 2.0 * max(top, cyl["bottom_z_m"] + cyl["height_m"])
    lines = ["LIGGGHTS data file from demcal's timed_state.json", "",
             f"{len(spheres)} atoms", f"{len(types)} atom types", "",
             f"{-half!r} {half!r} xlo xhi", f"{-half!r} {half!r} ylo yhi",
             f"{state['geometry']['floor_z_m'] - 0.1 * half!r} {z_hi!r} zlo zhi", "", "Atoms", ""]
    next_free = len(clumps) + 1
    for n, s in enumerate(spheres, start=1):
        if s["clump_id"] >= 0:
            mol = mol_of_clump[s["clump_id"]]
        else:
            mol, next_free = next_free, next_free + 1
        lines.append(f"{n} {types[s['material']]} {s['x']!r} {s['y']!r} {s['z']!r} {2 * s['radius']!r} "
                     f"{float(mats[s['material']]['density'])!r} {mol}")
    lines += ["", "Velocities", ""]
    for n, s in enumerate(spheres, start=1):
        lines.append(f"{n} " + " ".join(repr(v) for v in s["vel"] + s["ang_vel"]))
    Path(path).write_text("\n".join(lines) + "\n")
    return len(clumps)


def energy_ceiling(state, factor=2.0):
    """KE bound for the sanity check: factor x the potential energy the spheres could release by
    falling to the floor (as yade_scripts' watchdog; no physical flow exceeds it)."""
    g, z0 = state["gravity_m_s2"], state["geometry"]["floor_z_m"]
    return factor * sum(float(state["materials"][s["material"]]["density"]) * 4 / 3 * math.pi
                        * s["radius"] ** 3 * g * max(s["z"] - z0, 0.0) for s in state["spheres"])


def write_inputs(state, workdir):
    workdir = Path(workdir)
    n_clumps = write_data_file(state, workdir / "packing.data")
    types = atom_types(state)
    names = sorted(types, key=types.get)
    tables = pair_tables(state)
    cyl = state["geometry"]["cylinder"]
    if cyl.get("lifted") or any(abs(v) > 0 for v in cyl.get("vel_m_s", (0, 0, 0))):
        raise ValueError("liggghts_bench: the timed state has a moving/lifted cylinder; only a "
                         "standing cylinder is mapped (a zcylinder primitive)")
    fmt = lambda xs: " ".join(f"{x:.10g}" for x in xs)
    steps = int(state["steps"])
    # clump members skip their siblings; with no clumps, exclude nothing
    group = f"group clumped molecule <> 1 {n_clumps}" if n_clumps else "group clumped molecule == 0"
    text = Template((HERE / "liggghts_bench.in").read_text()).substitute(
        data_file="packing.data", skin=f"{2 * state['verlet_distance_m']:.6g}",
        n_types=len(types),
        young=fmt(float(state["materials"][m]["young_modulus"]) for m in names),
        poisson=fmt(float(state["materials"][m]["poisson_ratio"]) for m in names),
        restitution=fmt(tables["restitution"]), friction=fmt(tables["friction"]),
        rolling=fmt(tables["rolling"]), cohesion=fmt(tables["cohesion"]),
        wall_type=types[state["geometry"]["wall_material"]],
        floor_z=f"{state['geometry']['floor_z_m']!r}", cyl_radius=f"{cyl['radius_m']!r}",
        gravity=f"{state['gravity_m_s2']!r}", dt=f"{state['dt_s']!r}",
        thermo_every=max(1, steps // 10), warmup=WARMUP_STEPS, steps=steps)
    # read_data must come before `group`, and the group before neigh_modify's exclude
    text = text.replace("read_data       packing.data\n", f"read_data       packing.data\n{group}\n")
    (workdir / "in.bench").write_text(text)
    return tables


def parse_log(text):
    loops = [tuple(float(x) for x in m.groups()) for m in LOOP_RE.finditer(text)]
    thermo = [(int(m.group(1)), int(m.group(2)), float(m.group(3)))
              for m in (THERMO_RE.match(line) for line in text.splitlines()) if m]
    dangerous = re.findall(r"Dangerous builds = (\d+)", text)
    return loops, thermo, int(dangerous[-1]) if dangerous else None


def run_liggghts(state_path, binary=LIGGGHTS, keep=None, repeats=3):
    """Run the benchmark `repeats` times (best loop time kept, as the YADE variants); returns its
    figures and the sanity verdict of the last run (`sane`: no atom lost, KE finite and bounded)."""
    state = json.loads(Path(state_path).read_text())
    loop_times = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(keep or tmp)
        work.mkdir(parents=True, exist_ok=True)
        tables = write_inputs(state, work)
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for _ in range(repeats):
            t0 = time.time()
            proc = subprocess.run([binary, "-in", "in.bench", "-log", "log.liggghts", "-echo", "none",
                                   "-nocite"], cwd=work, env=env, capture_output=True, text=True,
                                  errors="replace")
            wall = time.time() - t0
            out = proc.stdout + proc.stderr
            if proc.returncode != 0 or not LOOP_RE.search(out):
                tail = "\n".join(out.strip().splitlines()[-15:])
                raise RuntimeError(f"liggghts failed (exit {proc.returncode}) in {work}:\n{tail}")
            loop_times.append(parse_log(out)[0][-1][0])
    loops, thermo, dangerous = parse_log(out)
    _, procs, steps, atoms = loops[-1]
    loop_s = min(loop_times)
    n = len(state["spheres"])
    kes = [ke for _, _, ke in thermo]
    ceiling = energy_ceiling(state)
    lost = "Lost atoms" in out or any(a != n for _, a, _ in thermo)
    bounded = all(math.isfinite(k) for k in kes) and max(kes) <= ceiling
    return {
        "n_spheres": n, "atoms_end": int(atoms), "steps": int(steps), "procs": int(procs),
        "loop_s": loop_s, "loop_s_all": loop_times, "sphere_steps_per_s": atoms * steps / loop_s,
        "process_wall_s": wall,
        "ke_start_J": kes[0], "ke_end_J": kes[-1], "ke_max_J": max(kes), "ke_ceiling_J": ceiling,
        "lost_atoms": lost, "dangerous_builds": dangerous, "sane": (not lost) and bounded,
        "skin_m": 2 * state["verlet_distance_m"], "dt_s": state["dt_s"], "pair_tables": tables,
        "types": atom_types(state),
    }


def describe(r):
    """One printable paragraph: throughput and the sanity check."""
    verdict = "sane" if r["sane"] else "NOT SANE: do not trust its throughput"
    return (f"LIGGGHTS 3.8: {r['atoms_end']}/{r['n_spheres']} atoms kept, {r['steps']} steps on "
            f"{r['procs']} proc, best loop {r['loop_s']:.3f} s of {len(r['loop_s_all'])} "
            f"({r['process_wall_s']:.1f} s per process), "
            f"{r['sphere_steps_per_s']:.3e} sphere-steps/s; KE start {r['ke_start_J']:.3g} J, max "
            f"{r['ke_max_J']:.3g} J, end {r['ke_end_J']:.3g} J (ceiling {r['ke_ceiling_J']:.3g} J), "
            f"lost atoms: {'yes' if r['lost_atoms'] else 'no'}, dangerous neighbour builds: "
            f"{r['dangerous_builds']} -> {verdict}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("state", help="timed_state.json from yade_scripts/repose.py (benchmark mode)")
    ap.add_argument("--liggghts", default=LIGGGHTS)
    ap.add_argument("--keep", default=None, help="write the inputs and log into this folder")
    args = ap.parse_args()
    r = run_liggghts(args.state, args.liggghts, args.keep)
    print(describe(r))
    print(json.dumps({k: v for k, v in r.items() if k != "pair_tables"}, indent=1))


if __name__ == "__main__":
    main()
