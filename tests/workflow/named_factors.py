"""config/tiny.yaml with its factor ids renamed to free identifiers (as Design-Expert's named
factors): the same study, so every simulation gets the same seed and levels under other names."""
from __future__ import annotations

import copy
import re

import yaml

from demcal.config import load_config
from demcal.paths import CONFIG_DIR

NAMES = {"X1": "e_RHB_RRS", "X2": "mus_RHB_RRS", "X3": "mur_RHB_RRS", "X4": "e_RRS", "X5": "mus_RRS",
         "X6": "mur_RRS", "X7": "mus_RRS_steel", "X8": "mur_RRS_steel", "X9": "gamma_RRS",
         "X10": "gamma_RHB_RRS"}


def rename_term(term: str) -> str:
    """'X4X6' -> 'e_RRS:mur_RRS', 'X4^2' -> 'e_RRS^2', 'X9' -> 'gamma_RRS'."""
    square = term.endswith("^2")
    ids = re.findall(r"X\d+", term)
    return f"{NAMES[ids[0]]}^2" if square else ":".join(NAMES[i] for i in ids)


def named_config(source=CONFIG_DIR / "tiny.yaml") -> dict:
    cfg = copy.deepcopy(load_config(source))
    cfg["factors"] = {NAMES[k]: v for k, v in cfg["factors"].items()}
    for section in ("screening", "response_surface"):
        if cfg[section].get("factors"):
            cfg[section]["factors"] = [NAMES[f] for f in cfg[section]["factors"]]
    rs = cfg["response_surface"]
    rs["ranges"] = {NAMES[k]: v for k, v in (rs.get("ranges") or {}).items()}
    if rs.get("drop"):
        rs["drop"] = [rename_term(t) for t in rs["drop"]]
    cfg["study"]["name"] += "_named"
    return cfg


def write_named_config(path, refine: dict | None = None) -> str:
    """The named study as a config file; `refine` replaces its calibration section."""
    cfg = named_config()
    if refine:
        cfg["calibration"] = dict(refine)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return str(path)
