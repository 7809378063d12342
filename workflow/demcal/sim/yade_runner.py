"""Run a script of yade_scripts/ in Debian's python3 with libyade, opening no network port.

The `yade` launcher starts a Python console on 0.0.0.0:9000 and an XMLRPC server on 0.0.0.0:21000
for every run; on a shared node that is a remote shell. Debian's /usr/bin/python3 importing the
`yade` package from libyade's yade-double/py folder runs the same engine with neither.
"""
from __future__ import annotations

import functools
import hashlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from demcal.errors import UserError
from demcal.paths import YADE_SCRIPTS
SYSTEM_PYTHON = os.environ.get("DEMCAL_YADE_PYTHON", "/usr/bin/python3")


@functools.lru_cache(maxsize=1)
def yade_pythonpath() -> str:
    """libyade's yade-double/py folder, from dpkg (fallback: the usual Debian path)."""
    try:
        out = subprocess.run(["dpkg", "-L", "libyade"], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if line.endswith("yade-double/py"):
                return line
    except (OSError, subprocess.CalledProcessError):
        pass
    guess = "/usr/lib/x86_64-linux-gnu/yade-double/py"
    if Path(guess).is_dir():
        return guess
    raise UserError("YADE is not installed: run `make setup` (apt-get install -y yade)")


def scripts_fingerprint(root: Path | None = None) -> str:
    """Hash of every file under yade_scripts/ (path and content): the simulation code's version.
    A run's parameters do not say which code made it, and a change of the scene code can move the
    packing at the same seed (2026-12-21: piles of seed 101 at 32.3 deg before 5699602, 42.3 deg
    after, same parameters), so caches compare it too (code_identity; demcal.diagnose.simulate.cached). Not
    memoised: a long process (a benchmark) must see an edit made while it runs (a few ms per run)."""
    root = YADE_SCRIPTS if root is None else Path(root)  # another tree: e.g. a commit's, unpacked
    h = hashlib.sha256()
    for f in sorted(p for p in root.rglob("*.py") if "__pycache__" not in p.parts):
        h.update(f.relative_to(root).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:12]


class SimulationError(RuntimeError):
    def __init__(self, message, log_path):
        super().__init__(message)
        self.log_path = log_path


# glibc picks libm's exp/pow/sin/... per CPU (FMA / AVX2 variants) and numpy its SIMD loops; the last
# bits differ, and a chaotic pour turns them into another packing: a tiny pile of seed 102 stands at
# 42.08 deg on an AVX2+FMA CPU and at 38.48 deg with those variants masked, at the same wall time
# (docs/measurements/2026-12-21-cpu-math). Masking them gives every x86-64 CPU the same path.
PORTABLE_GLIBC = "glibc.cpu.hwcaps=-AVX512F,-AVX2,-FMA,-FMA4,-AVX"
PORTABLE_NUMPY = "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX2 FMA3 AVX F16C"


def portable_math() -> bool:
    """DEMCAL_PORTABLE_MATH=1: YADE runs on the CPU-independent math path (opt-in until the test
    suite has been validated on it; then the default)."""
    return os.environ.get("DEMCAL_PORTABLE_MATH", "0") == "1"


def math_path() -> str:
    """Which math variants a YADE run here gets: 'portable' (masked), else the CPU's FMA/AVX2
    support as glibc sees it (/proc/cpuinfo flags), or the machine type off x86-64."""
    import platform
    if portable_math():
        return "portable"
    if platform.machine() not in ("x86_64", "AMD64"):
        return platform.machine()
    try:
        flags = next((ln.split(":", 1)[1].split() for ln in open("/proc/cpuinfo") if ln.startswith("flags")), [])
    except OSError:
        flags = []
    # glibc's libm picks, in this order: FMA+AVX2, FMA4, AVX (sin, cos, tan, atan), else SSE2
    # (sysdeps/x86_64/fpu/multiarch/ifunc-fma.h, ifunc-fma4.h, ifunc-avx-fma4.h)
    have = set(flags)
    level = "fma+avx2" if {"fma", "avx2"} <= have else "fma4" if "fma4" in have else "avx" if "avx" in have else "sse2"
    return "x86-64 " + level


def code_identity() -> dict:
    """What besides the parameters decides a run's numbers: the scene code and the math path."""
    return {"yade_scripts": scripts_fingerprint(), "math": math_path()}


def yade_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = yade_pythonpath()
    env["OMP_NUM_THREADS"] = "1"   # -j1 is bit-reproducible and OpenMP gains little here
    env.pop("PYTHONHOME", None)
    if portable_math():
        env["GLIBC_TUNABLES"] = ":".join(t for t in (env.get("GLIBC_TUNABLES"), PORTABLE_GLIBC) if t)
        env["NPY_DISABLE_CPU_FEATURES"] = PORTABLE_NUMPY
    return env


def run_script(script: str, params: dict, outdir: Path, timeout=None) -> dict:
    """Write params.json, run yade_scripts/<script>, return its result.json.

    Raises SimulationError (with the log path) when the script fails; then no result.json exists.
    """
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    code = code_identity()  # before the run: the code it starts with
    params_path = outdir / "params.json"
    params_path.write_text(json.dumps(params, indent=2, sort_keys=True) + "\n")
    cmd = [SYSTEM_PYTHON, str(YADE_SCRIPTS / script), str(params_path), str(outdir)]
    with open(outdir / "yade_stdout.txt", "w") as out:
        returncode, cpu = _run_measured(cmd, out, timeout)
    result = outdir / "result.json"
    log = outdir / "log.txt"
    if returncode != 0 or not result.exists():
        tail = ""
        for f in (log, outdir / "yade_stdout.txt"):
            if f.exists():
                lines = f.read_text(errors="replace").strip().splitlines()
                tail = "\n".join(lines[-15:])
                if tail:
                    break
        if result.exists():
            result.unlink()
        raise SimulationError(f"{script} failed (exit {returncode}); log {log}:\n{tail}", log)
    out = json.loads(result.read_text())
    out["code"] = code  # which scene code and math path made this run (caches compare it)
    out["cpu_time_s"] = cpu  # the YADE process' own user + system time (benchmarks compare CPU, not wall)
    return out


def _run_measured(cmd, out, timeout) -> tuple[int, float]:
    """Run cmd; (exit code, its CPU seconds). os.wait4 gives this child's own resource use: the
    process-wide RUSAGE_CHILDREN would mix runs that threads (diagnose --jobs 2) start together."""
    proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, env=yade_env())
    t0 = time.monotonic()
    while True:
        pid, status, ru = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if timeout is not None and time.monotonic() - t0 > timeout:
            proc.kill()
            os.wait4(proc.pid, 0)
            proc.returncode = -9
            raise subprocess.TimeoutExpired(cmd, timeout)
        time.sleep(0.2)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, ru.ru_utime + ru.ru_stime
