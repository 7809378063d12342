"""Fingerprints of a study config: what decides whether a finished simulation is still current.

A simulation rule carries its physics hash as a parameter, so Snakemake reruns it exactly when
something it depends on changes, and not when a target, a drop list or a plot option does.
"""
from __future__ import annotations

import hashlib
import json

PHYSICS_SECTIONS = ("gravity", "materials", "particles", "mix", "contact", "factors", "repose_test")

# Keys of bending_test that only the comparison reads: a new measurement reruns the summary, not the mats.
BENDING_COMPARISON_KEYS = ("measured_strength_Pa", "paper_simulated_strength_Pa", "paper_r2", "measured_curve_csv")


def _digest(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, default=str).encode()).hexdigest()[:16]


def physics_hash(cfg, profile: str) -> str:
    """Hash of everything a repose simulation depends on: a change reruns the simulations (params
    trigger), a change of the target or the statistics does not."""
    sub = {k: cfg.get(k) for k in PHYSICS_SECTIONS}
    sub["profile_settings"] = cfg["profiles"][profile]
    return _digest(sub)


def bending_physics_hash(cfg, profile: str) -> str:
    """physics_hash plus the mat test and its profile: the rerun trigger of a bending run."""
    bt = {k: v for k, v in (cfg.get("bending_test") or {}).items() if k not in BENDING_COMPARISON_KEYS}
    return _digest({"repose": physics_hash(cfg, profile), "bending_test": bt,
                    "bending_profile": (cfg.get("bending_profiles") or {}).get(profile)})


def text_hash(text: str) -> str:
    """Short content hash for file names (same text, same name)."""
    return hashlib.sha256(text.encode()).hexdigest()[:12]
