"""Where things are in the repository: the one place that knows the layout.

Every module that needs a repository file asks here, so that moving a folder is one edit.
"""
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / "config"
DEFAULT_CONFIG = CONFIG_DIR / "config.yaml"
PAPER_DIR = CONFIG_DIR / "paper"            # the reference paper's tables, read by the study
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
YADE_SCRIPTS = ROOT / "yade_scripts"


def from_root(path) -> Path:
    """A path as the workflow reads it: absolute as given, relative to the working directory
    when it exists there, else relative to the repository root."""
    p = Path(path)
    return p if p.is_absolute() or p.exists() else ROOT / p
