"""A diagnosis run cache packed small enough to commit, and unpacked into a fresh cache.

Sessions here start on a bare machine: a cache folder (demcal diagnose --cache, the signatures',
the twins benchmark's) does not survive, and its cold start (baseline, sensitivities, six
signatures: ~50 min at tiny on 2 cores) would be paid again each time. An archive keeps of every
run folder only what a diagnosis reads back (result.json, the mat's compression.csv and
bending.csv, the pile's yade/particles.csv; no logs, images or bond tables), as tar.xz.

Unpacking never overwrites: a run folder already in the cache is kept, and a run made by other
simulation code or on another math path (its result.json's simulation.code differs from
demcal.sim.yade_runner.code_identity() here) is left out, since the same seed may pack otherwise;
the diagnosis then simulates it as if it were not there. Signature files are not packed: they are
recomputed from the runs without simulating.
"""
from __future__ import annotations

import io
import json
import subprocess
import tarfile
import tempfile
from pathlib import Path

from demcal.errors import UserError

KEPT = ("result.json", "compression.csv", "bending.csv", "yade/particles.csv")
MANIFEST = "manifest.json"


def run_folders(cache: Path) -> list[Path]:
    """Every finished run folder under cache (a folder with result.json that is not a yade/ folder)."""
    return sorted(p.parent for p in Path(cache).rglob("result.json") if p.parent.name != "yade")


def commit_fingerprint(commit: str, repo: Path) -> str:
    """scripts_fingerprint() of yade_scripts/ as it is at a git commit (for runs made before runs
    recorded it: their code is known only as the commit the run was started from)."""
    from demcal.sim import yade_runner
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", str(repo), "archive", commit, "yade_scripts"],
                                 capture_output=True, check=False)
        if archive.returncode != 0:
            raise UserError(f"--code-commit {commit}: git archive failed: {archive.stderr.decode().strip()}")
        with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as t:
            t.extractall(tmp, filter="data")
        old = yade_runner.YADE_SCRIPTS
        try:
            yade_runner.YADE_SCRIPTS = Path(tmp) / "yade_scripts"
            return yade_runner.scripts_fingerprint()
        finally:
            yade_runner.YADE_SCRIPTS = old


def stamp(cache: Path, code_commit: str, *, repo: Path | None = None) -> int:
    """Write the code identity into every run folder under cache that lacks one, in place (runs made
    before runs recorded it, 2026-12-21): code_commit's yade_scripts hash and this machine's math
    path, which the caller vouches for. Returns how many were stamped."""
    from demcal.files import write_json_atomic
    from demcal.sim.yade_runner import math_path
    code = {"yade_scripts": commit_fingerprint(code_commit, repo or Path.cwd()), "math": math_path()}
    n = 0
    for folder in run_folders(cache):
        result = json.loads((folder / "result.json").read_text())
        sim = result.setdefault("simulation", {})
        if sim.get("code"):
            continue
        sim["code"] = dict(code)
        sim["code_source"] = f"stamped in place: made from commit {code_commit} on this machine"
        write_json_atomic(folder / "result.json", result)
        n += 1
    return n


def pack(cache: Path, archive: Path, *, code_commit: str | None = None, repo: Path | None = None,
         note: str = "") -> dict:
    """Write archive (tar.xz) from cache; returns the manifest. A run whose result.json does not
    name its code is stamped with code_commit's yade_scripts fingerprint and this machine's math
    path when a commit is given (the caller vouches that the run was made from that commit, here),
    else left out."""
    from demcal.sim.yade_runner import math_path
    cache = Path(cache)
    stamp = {"yade_scripts": commit_fingerprint(code_commit, repo or Path.cwd()), "math": math_path()} \
        if code_commit else None
    packed, unstamped, codes = 0, [], {}
    archive.parent.mkdir(parents=True, exist_ok=True)
    with tarfile.open(archive, "w:xz") as tar:
        for folder in run_folders(cache):
            result = json.loads((folder / "result.json").read_text())
            sim = result.setdefault("simulation", {})
            if not sim.get("code"):
                if stamp is None:
                    unstamped.append(str(folder.relative_to(cache)))
                    continue
                sim["code"] = dict(stamp)
                sim["code_source"] = f"stamped when packed: made from commit {code_commit} on this machine"
            name = json.dumps(sim["code"], sort_keys=True)
            codes[name] = codes.get(name, 0) + 1
            rel = folder.relative_to(cache)
            for name in KEPT:
                src = folder / name
                if not src.is_file():
                    continue
                data = (json.dumps(result, indent=1) + "\n").encode() if name == "result.json" else src.read_bytes()
                info = tarfile.TarInfo(f"runs/{rel.as_posix()}/{name}")
                info.size, info.mtime = len(data), 0  # mtime 0: the same runs give the same archive
                tar.addfile(info, io.BytesIO(data))
            packed += 1
        manifest = {"runs": packed, "code": codes, "left_out_unrecorded_code": unstamped, "note": note}
        data = (json.dumps(manifest, indent=1) + "\n").encode()
        info = tarfile.TarInfo(MANIFEST)
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    return manifest


def unpack(archive: Path, cache: Path, *, log=print) -> dict:
    """Add the archive's runs to cache: {'added', 'kept' (already there), 'other_code'}."""
    from demcal.sim.yade_runner import code_identity
    archive, cache = Path(archive), Path(cache)
    if not archive.is_file():
        raise UserError(f"{archive}: no such run archive (made by `demcal cache pack`)")
    now = code_identity()
    counts = {"added": 0, "kept": 0, "other_code": 0}
    try:
        tar = tarfile.open(archive, "r:xz")
    except (tarfile.TarError, OSError) as exc:
        raise UserError(f"{archive}: not a run archive of `demcal cache pack` ({exc})") from exc
    with tar:
        members = {m.name[len("runs/"):-len("/result.json")]: m for m in tar.getmembers()
                   if m.isfile() and m.name.startswith("runs/") and m.name.endswith("/result.json")}
        for rel, m in sorted(members.items()):
            target = cache / rel
            if (target / "result.json").is_file():
                counts["kept"] += 1
                continue
            result = json.loads(tar.extractfile(m).read())
            if (result.get("simulation") or {}).get("code") != now:
                counts["other_code"] += 1
                continue
            for name in KEPT[1:]:
                try:
                    data = tar.extractfile(f"runs/{rel}/{name}").read()
                except KeyError:
                    continue
                (target / name).parent.mkdir(parents=True, exist_ok=True)
                (target / name).write_bytes(data)
            (target / "result.json").write_text(json.dumps(result, indent=1) + "\n")  # last: marks it finished
            counts["added"] += 1
    log(f"run archive {archive}: {counts['added']} run(s) added to {cache}, {counts['kept']} already there, "
        f"{counts['other_code']} made by other simulation code or math path (left out; here {now})")
    return counts
