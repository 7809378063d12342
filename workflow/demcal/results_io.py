"""Result files of the venv side, written atomically: a reader sees the old file or the whole new
one, never half of one, and a run that fails before this point leaves no result that looks valid."""
import json
import os
from pathlib import Path


def write_json_atomic(path, data) -> None:
    path = Path(path)
    tmp = path.with_name(f"{path.name}.tmp{os.getpid()}")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, path)
