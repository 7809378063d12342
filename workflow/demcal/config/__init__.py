"""The study config: load (YAML, `extends`), schema validation with defaults, cross-field checks,
and the fingerprints (physics hashes) that decide when a simulation reruns."""
from demcal.config.load import (deep_merge, load_config, profile_settings, resolve_extends,  # noqa: F401
                                run_defaults, schema_defaults, validate_config)
