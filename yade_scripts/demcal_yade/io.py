"""Files in and out of a YADE run: one JSON in, JSON/CSV out, written atomically.

A result file appears only when the run finished and passed its checks (written to a temporary
name, then renamed), so a crashed run never leaves output that looks valid.
"""
import json
import math
import os
import sys
import time


def load_params(path):
    with open(path) as fh:
        return json.load(fh)


def write_json_atomic(path, data):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as fh:
        json.dump(data, fh, indent=2, sort_keys=True, allow_nan=False)
        fh.write("\n")
    os.replace(tmp, path)


def write_csv_atomic(path, header, rows):
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as fh:
        fh.write(",".join(header) + "\n")
        for row in rows:
            fh.write(",".join(_fmt(v) for v in row) + "\n")
    os.replace(tmp, path)


def _fmt(v):
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else "nan"
    return str(v)


class Log:
    """Timestamped log to OUTDIR/log.txt and stderr (Snakemake keeps stderr in the rule's log)."""

    def __init__(self, outdir, name="log.txt"):
        self.path = os.path.join(outdir, name)
        self.fh = open(self.path, "w")
        self.t0 = time.time()

    def __call__(self, msg):
        line = f"[{time.time() - self.t0:8.1f}s] {msg}"
        self.fh.write(line + "\n")
        self.fh.flush()
        print(line, file=sys.stderr, flush=True)


class SimulationFailed(RuntimeError):
    """Diverged, left the domain or never came to rest: the script exits non-zero, no result."""


def main_guard(fn):
    """Run `fn(params, outdir, log)` from argv; exit 3 with a one-line reason on SimulationFailed."""
    if len(sys.argv) != 3:
        print(f"usage: python3 {sys.argv[0]} PARAMS.json OUTDIR", file=sys.stderr)
        sys.exit(2)
    params_path, outdir = sys.argv[1], sys.argv[2]
    os.makedirs(outdir, exist_ok=True)
    result = os.path.join(outdir, "result.json")
    if os.path.exists(result):
        os.remove(result)  # never leave an old result beside a new log
    log = Log(outdir)
    try:
        fn(load_params(params_path), outdir, log)
    except SimulationFailed as exc:
        log(f"SIMULATION FAILED: {exc}")
        print(f"simulation failed: {exc} (log: {log.path})", file=sys.stderr)
        sys.exit(3)
    except Exception:  # a bug or bad parameter: keep the traceback in the run's own log
        import traceback
        log("SCRIPT ERROR:\n" + traceback.format_exc())
        sys.exit(1)
