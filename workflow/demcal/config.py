"""Study configuration: load YAML, fill defaults and validate against the JSON schema.

The schema (workflow/schemas/config.schema.yaml) is the single description of the config; the
Snakefile validates with `snakemake.utils.validate` against the same file, and the CLI uses
`jsonschema` directly, so both reject the same configs with a message naming the field.
"""
from __future__ import annotations

import copy
from pathlib import Path

import yaml

from demcal.errors import UserError

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_CONFIG = ROOT / "config" / "config.yaml"
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"


def load_config(path=None) -> dict:
    path = Path(path or DEFAULT_CONFIG)
    try:
        cfg = yaml.safe_load(path.read_text())
    except FileNotFoundError:
        raise UserError(f"config file {path} not found") from None
    except yaml.YAMLError as exc:
        raise UserError(f"{path}: not valid YAML: {exc}") from None
    if not isinstance(cfg, dict):
        raise UserError(f"{path}: the config must be a mapping of sections")
    validate_config(cfg, source=str(path))
    return cfg


def validate_config(cfg: dict, source="config") -> dict:
    """Schema check (with defaults filled in), then the cross-field checks a schema cannot say."""
    if SCHEMA.exists():
        import jsonschema
        schema = yaml.safe_load(SCHEMA.read_text())
        validator = jsonschema.Draft202012Validator(schema)
        errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.absolute_path))
        if errors:
            e = errors[0]
            where = ".".join(str(p) for p in e.absolute_path) or "(top level)"
            raise UserError(f"{source}: {where}: {e.message}")
    from demcal.config_checks import check_consistency
    check_consistency(cfg, source)
    return cfg


def profile_settings(cfg: dict, name: str) -> dict:
    try:
        return copy.deepcopy(cfg["profiles"][name])
    except KeyError:
        raise UserError(f"profile {name!r} is not defined; config.profiles has "
                        f"{sorted(cfg.get('profiles', {}))}") from None
