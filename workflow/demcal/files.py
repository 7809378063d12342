"""Result files of the venv side: written atomically (a reader sees the old file or the whole new
one, never half of one, and a run that fails before this point leaves no result that looks
valid), rewritten only when their text changed (Snakemake then sees no new input), read back."""
import json
import os
from pathlib import Path


def write_json_atomic(path, data) -> None:
    path = Path(path)
    tmp = path.with_name(f"{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)


def write_if_changed(path, text: str) -> Path:
    """Keep the mtime of an unchanged file, so Snakemake does not see a new input."""
    path = Path(path)
    if path.is_file() and path.read_text() == text:
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return path


def load_result(path) -> dict:
    """A run's result.json (or any JSON file the workflow wrote)."""
    return json.loads(Path(path).read_text())
