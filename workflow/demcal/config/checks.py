"""Cross-field checks of a study config (what JSON schema cannot express). Each message names
the field and the fix; all run before any simulation starts."""
from __future__ import annotations

from demcal.errors import UserError


def _pair_materials(pair):
    return pair.split("-")


def check_consistency(cfg: dict, source="config"):
    def fail(field, msg):
        raise UserError(f"{source}: {field}: {msg}")

    mats = cfg.get("materials", {})
    particle_mats = sorted(m for m, v in mats.items() if v.get("role", "particle") == "particle")
    wall_mats = sorted(m for m, v in mats.items() if v.get("role") == "wall")
    for m, v in mats.items():
        if "young_modulus" not in v and "shear_modulus" not in v:
            fail(f"materials.{m}", "give young_modulus or shear_modulus (Pa)")
    for m in cfg.get("particles", {}):
        if m not in particle_mats:
            fail(f"particles.{m}", f"no particle material {m!r} in materials (have {particle_mats})")
    for m in particle_mats:
        if m not in cfg.get("particles", {}):
            fail(f"particles", f"material {m!r} has no particle description")
    for m, p in cfg.get("particles", {}).items():
        if p.get("shape") == "sphere":
            for key in ("radius_min", "radius_max"):
                if key not in p:
                    fail(f"particles.{m}.{key}", "a sphere particle needs radius_min and radius_max (m)")
            if not p["radius_min"] <= p["radius_max"]:
                fail(f"particles.{m}.radius_min", "must not exceed radius_max")
        if p.get("shape") == "clump" and not p.get("spheres"):
            fail(f"particles.{m}.spheres", "a clump needs its member spheres [x, y, z, r]")
    mix = cfg.get("mix", {})
    for m in particle_mats:
        if m not in mix.get("volume_ratio", {}):
            fail("mix.volume_ratio", f"particle material {m!r} has no share in the mix")
    for m in mix.get("volume_ratio", {}):
        if m not in particle_mats:
            fail(f"mix.volume_ratio.{m}", f"unknown particle material (have {particle_mats})")
    if mix.get("basis") == "bulk":
        for m in particle_mats:
            if m not in mix.get("packing_fraction", {}):
                fail("mix.packing_fraction", f"basis 'bulk' needs the packing fraction of {m}")
    pairs = cfg.get("contact", {}).get("pairs", {})
    for key in pairs:
        parts = _pair_materials(key)
        if len(parts) != 2 or any(p not in mats for p in parts):
            fail(f"contact.pairs.{key}", f"a pair is two material names joined by '-' (have {sorted(mats)})")
        if "-".join(sorted(parts)) != key:
            fail(f"contact.pairs.{key}", f"write the pair as {'-'.join(sorted(parts))!r} (names sorted)")
    needed = set()
    for i, a in enumerate(particle_mats):
        for b in particle_mats[i:] + wall_mats:
            needed.add("-".join(sorted((a, b))))
    missing = sorted(needed - set(pairs))
    if missing:
        fail("contact.pairs", f"missing pair(s) {missing}: every particle-particle and particle-wall "
                              f"pair needs its properties")
    dp = cfg.get("contact", {}).get("default_pair")
    if dp is not None and dp not in pairs:
        fail("contact.default_pair", f"{dp!r} is not one of contact.pairs")
    factors = cfg.get("factors", {})
    for fid, f in factors.items():
        if f["pair"] not in pairs:
            fail(f"factors.{fid}.pair", f"{f['pair']!r} is not one of contact.pairs {sorted(pairs)}")
        if f["parameter"] not in pairs[f["pair"]]:
            fail(f"factors.{fid}.parameter",
                 f"pair {f['pair']} has no property {f['parameter']!r} (has {sorted(pairs[f['pair']])})")
        if not f["low"] < f["high"]:
            fail(f"factors.{fid}", f"low ({f['low']}) must be below high ({f['high']})")
    for section in ("screening", "response_surface", "verification"):
        s = cfg.get(section, {})
        for fid in s.get("factors", []) or []:
            if fid not in factors:
                fail(f"{section}.factors", f"{fid!r} is not a factor id (have {sorted(factors)})")
    rs = cfg.get("response_surface", {})
    for fid, rng in (rs.get("ranges") or {}).items():
        if fid not in factors:
            fail(f"response_surface.ranges.{fid}", f"not a factor id (have {sorted(factors)})")
        if not rng["low"] < rng["high"]:
            fail(f"response_surface.ranges.{fid}", f"low ({rng['low']}) must be below high ({rng['high']})")
    rt = cfg.get("repose_test", {})
    if rt and rt.get("wall_material", "steel") not in wall_mats:
        fail("repose_test.wall_material", f"not a wall material (have {wall_mats})")
    prof = cfg.get("profile")
    if prof is not None and prof not in cfg.get("profiles", {}):
        fail("profile", f"{prof!r} is not defined in profiles ({sorted(cfg.get('profiles', {}))})")
    for name in cfg.get("job_runtime_min") or {}:
        if name not in cfg.get("profiles", {}):
            fail(f"job_runtime_min.{name}", f"not a profile (have {sorted(cfg.get('profiles', {}))}): "
                                            f"name a profile or drop the entry")
    check_stages(cfg, source)


def check_stages(cfg: dict, source="config"):
    """The design stages (screening, response surface, optimisation, verification)."""
    def fail(field, msg):
        raise UserError(f"{source}: {field}: {msg}")

    factors = cfg.get("factors", {})
    sc = cfg.get("screening", {})
    pb_factors = sc.get("factors") or list(factors)
    runs = int(sc.get("runs", 12))
    if len(pb_factors) > runs - 1:
        fail("screening.runs", f"a PB design of {runs} runs holds at most {runs - 1} factors, "
                               f"screening.factors has {len(pb_factors)}")
    rs = cfg.get("response_surface", {})
    if (cfg.get("calibration", {}).get("fidelities") or {}).get("cheap") and cfg["calibration"].get("method") != "sequential":
        fail("calibration.fidelities", "a cheap fidelity is used by method 'sequential' only: set method: sequential "
                                       "or remove fidelities")
    if (((cfg.get("calibration", {}).get("posterior") or {}).get("bending") or {}).get("enabled")
            and cfg["calibration"].get("method") != "sequential"):
        fail("calibration.posterior.bending.enabled", "the posterior is the sequential search's (method "
                                                      "'sequential'): set method: sequential or disable it")
    if cfg.get("calibration", {}).get("method") == "sequential":
        check_sequential(cfg, source)
    elif not rs.get("from_screening", False):
        if not rs.get("factors"):
            fail("response_surface.factors", "list the 3-7 factors of the Box-Behnken design "
                                             "(or set response_surface.from_screening: true)")
        rs_factors = rs["factors"]
        if len(rs_factors) < 3 or len(rs_factors) > 7:
            fail("response_surface.factors", f"a Box-Behnken design needs 3-7 factors, got {len(rs_factors)}")
        from demcal.stats.rsm import normalise_term  # here: config loading stays free of statsmodels
        for term in rs.get("drop", []) or []:
            try:
                normalise_term(term, list(rs_factors))
            except UserError as exc:
                fail("response_surface.drop", f"{exc} (response_surface.factors {rs_factors})")
    if rs.get("reduction") == "drop" and not rs.get("drop"):
        fail("response_surface.drop", "reduction 'drop' needs the list of terms to drop")
    for fid, rng in (rs.get("ranges") or {}).items():
        if fid in factors and factors[fid]["parameter"] == "restitution" and not 0 < rng["low"]:
            fail(f"response_surface.ranges.{fid}.low", "a restitution coefficient must be above 0")
    opt = cfg.get("optimisation", {})
    if "target_deg" not in opt:
        fail("optimisation.target_deg", "the measured angle of repose to calibrate to is missing")
    if not (cfg.get("verification", {}).get("seeds", [1])):
        fail("verification.seeds", "give at least one seed")
    check_bending(cfg, source)


def check_sequential(cfg: dict, source="config"):
    """calibration.method: sequential: the factors it searches, and a budget the start design fits."""
    def fail(field, msg):
        raise UserError(f"{source}: {field}: {msg}")

    cal = cfg.get("calibration", {})
    seq = cal.get("sequential", {}) or {}
    if not cal.get("refine", False):
        fail("calibration.refine", "method 'sequential' hands its best setting to the refine stage, whose "
                                   "verification decides `calibrated`: set refine: true")
    if cfg.get("response_surface", {}).get("from_screening", False):
        fail("response_surface.from_screening", "method 'sequential' runs no Plackett-Burman screen to pick the "
                                                "factors from: set it false and list calibration.sequential.factors "
                                                "(or response_surface.factors)")
    names = seq.get("factors") or cfg.get("response_surface", {}).get("factors")
    if not names:
        fail("calibration.sequential.factors", "list the factors to search (or response_surface.factors)")
    for fid in names:
        if fid not in cfg.get("factors", {}):
            fail("calibration.sequential.factors", f"{fid!r} is not a factor id (have {sorted(cfg.get('factors', {}))})")
    from demcal.calibrate.sequential import default_start_settings  # scipy only when asked
    n_start = seq.get("start_settings") or default_start_settings(len(names))
    start = n_start * int(seq.get("start_seeds", 2))
    fid = cal.get("fidelities") or {}
    if fid.get("cheap"):
        profiles = cfg.get("profiles", {})
        if fid["cheap"] not in profiles:
            fail("calibration.fidelities.cheap", f"{fid['cheap']!r} is not a profile (have {sorted(profiles)})")
        if fid.get("expensive") not in (None, cfg.get("profile")):
            fail("calibration.fidelities.expensive", f"{fid['expensive']!r}: the expensive fidelity is the study's "
                                                     f"profile ({cfg.get('profile')!r}), at which the refine stage verifies; "
                                                     "set profile to it or leave expensive out")
        if fid["cheap"] == cfg.get("profile"):
            fail("calibration.fidelities.cheap", f"{fid['cheap']!r} is the study's profile: name a cheaper one")
        if fid.get("cheap_settings") is not None and fid["cheap_settings"] < n_start:
            fail("calibration.fidelities.cheap_settings", f"{fid['cheap_settings']} is below the expensive start's "
                                                          f"{n_start} settings (the expensive start is its first points)")
    pb = (cal.get("posterior") or {}).get("bending") or {}
    if pb.get("enabled"):
        where = "calibration.posterior.bending"
        if pb.get("measured_sd_Pa") is None:
            fail(f"{where}.measured_sd_Pa", "give the standard uncertainty of the measured strength in Pa (the "
                                            "paper prints no spread: e.g. the lab's sd over its repeats / sqrt(repeats))")
        if not (cfg.get("bending_test") or {}).get("measured_strength_Pa"):
            fail(f"{where}.enabled", "bending_test.measured_strength_Pa is the value to match: set it, or disable this")
        if cfg.get("profile") not in (cfg.get("bending_profiles") or {}):
            fail(f"{where}.enabled", f"profile {cfg.get('profile')!r} has no bending_profiles entry "
                                     f"(have {sorted(cfg.get('bending_profiles') or {})})")
    if int(seq.get("max_runs", 60)) < start:
        fail("calibration.sequential.max_runs", f"{seq.get('max_runs')} is below the start design's {start} runs "
                                                "(start_settings x start_seeds): raise it or shrink the start")


def check_bending(cfg: dict, source="config"):
    """verification.bending.enabled needs the mat test and the mat settings of the profile."""
    if not cfg.get("verification", {}).get("bending", {}).get("enabled", False):
        return
    where = "verification.bending.enabled"
    if not cfg.get("bending_test"):
        raise UserError(f"{source}: {where}: the bending verification needs a bending_test section "
                        f"(see config/config.yaml), or set it to false")
    prof = cfg.get("profile")
    if prof not in (cfg.get("bending_profiles") or {}):
        raise UserError(f"{source}: {where}: profile {prof!r} has no bending_profiles entry "
                        f"(have {sorted(cfg.get('bending_profiles') or {})}), or set it to false")
