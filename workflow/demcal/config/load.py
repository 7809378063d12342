"""Study configuration: load YAML, resolve `extends`, fill defaults and validate against the schema.

The schema (workflow/schemas/config.schema.yaml) is the single description of the config and of
its defaults; the Snakefile validates with `snakemake.utils.validate` against the same file and
the CLI with `jsonschema` extended to fill defaults the same way, so both see the same effective
config and reject the same configs with a message naming the field.
"""
from __future__ import annotations

import copy
import functools
from pathlib import Path

import yaml

from demcal.errors import UserError
from demcal.paths import DEFAULT_CONFIG, ROOT, SCHEMA


def deep_merge(base: dict, over: dict) -> dict:
    """`over` on top of `base`, mapping by mapping; lists and scalars in `over` replace, and a
    null in `over` removes the base's key (back to the schema default)."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        if v is None:
            out.pop(k, None)
        elif isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def resolve_extends(cfg: dict, root: Path) -> dict:
    """A config with `extends: PATH` (relative to the repository root) overrides that base."""
    seen = []
    while "extends" in cfg:
        path = Path(cfg["extends"])
        if not path.is_absolute():
            path = root / path
        if path in seen:
            raise UserError(f"extends: {path} extends itself")
        seen.append(path)
        if not path.is_file():
            raise UserError(f"extends: base config {path} not found")
        base = yaml.safe_load(path.read_text()) or {}
        over = {k: v for k, v in cfg.items() if k != "extends"}
        cfg = deep_merge(base, over)
    return cfg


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
    cfg = resolve_extends(cfg, ROOT)  # the same `extends:` rule as the workflow (common.smk)
    validate_config(cfg, source=str(path))
    return cfg


@functools.lru_cache(maxsize=4)
def _parsed_schema(path: str, mtime_ns: int) -> dict:
    return yaml.safe_load(Path(path).read_text())


def _schema() -> dict:
    """The schema, parsed once per file version: every run's parameters read it several times
    (a candidate mechanism's defaults), and the pure-Python YAML parse costs ~0.1 s each.
    A copy, so no caller can change the cached one."""
    return copy.deepcopy(_parsed_schema(str(SCHEMA), SCHEMA.stat().st_mtime_ns))


def _default_filling_validator():
    """Draft 2020-12 that also sets every missing property that has a schema `default` (the
    jsonschema FAQ recipe, the one snakemake.utils.validate uses), so the CLI fills what the
    workflow fills."""
    import jsonschema

    base = jsonschema.Draft202012Validator
    check_properties = base.VALIDATORS["properties"]

    def properties(validator, props, instance, schema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(name, copy.deepcopy(sub["default"]))
        yield from check_properties(validator, props, instance, schema)

    return jsonschema.validators.extend(base, {"properties": properties})


def validate_config(cfg: dict, source="config") -> dict:
    """Schema check, defaults filled in (in place), then the cross-field checks a schema cannot say."""
    import jsonschema

    schema = _schema()
    errors = sorted(jsonschema.Draft202012Validator(schema).iter_errors(cfg),
                    key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        where = ".".join(str(p) for p in e.absolute_path) or "(top level)"
        raise UserError(f"{source}: {where}: {e.message}")
    for _ in _default_filling_validator()(schema).iter_errors(cfg):
        pass  # valid already: the pass only fills defaults
    from demcal.config.checks import check_consistency
    check_consistency(cfg, source)
    return cfg


def run_defaults(definition: str) -> dict:
    """The `x-run-default` of every property of the schema's `$defs/<definition>`.

    Profile knobs carry their default under this key, not `default`: it is applied when a run's
    parameters are resolved (params.json), not filled into the config, so a profile written
    before a knob existed keeps its physics hash and its finished runs."""
    props = _schema()["$defs"][definition]["properties"]
    return {k: v["x-run-default"] for k, v in props.items() if "x-run-default" in v}


def schema_defaults(definition: str) -> dict:
    """The `default` of every property of the schema's `$defs/<definition>` (e.g. a candidate
    mechanism's settings, filled in for an entry listed by name only)."""
    props = _schema()["$defs"].get(definition, {}).get("properties", {})
    return {k: copy.deepcopy(v["default"]) for k, v in props.items() if "default" in v}


def profile_settings(cfg: dict, name: str) -> dict:
    try:
        return copy.deepcopy(cfg["profiles"][name])
    except KeyError:
        raise UserError(f"profile {name!r} is not defined; config.profiles has "
                        f"{sorted(cfg.get('profiles', {}))}") from None
