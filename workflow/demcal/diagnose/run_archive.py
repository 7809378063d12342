"""A diagnosis run cache packed small enough to commit, and unpacked into a fresh cache.

Sessions here start on a bare machine: a cache folder (demcal diagnose --cache, the signatures',
the twins benchmark's) does not survive, and its cold start (baseline, sensitivities, six
signatures: ~50 min at tiny on 2 cores) would be paid again each time. The archives keep of every
run folder only what a diagnosis reads back (result.json, the mat's compression.csv, the
displacement and stress columns of its bending.csv, the pile's yade/particles.csv; no logs,
images or bond tables), one tar.xz per setting, so that adding runs adds files rather than
rewriting one large one in the repository's history.

Unpacking never overwrites: a run folder already in the cache is kept, and a run made by other
simulation code or on another math path (its result.json's simulation.code differs from
demcal.sim.yade_runner.code_identity() here) is left out, since the same seed may pack otherwise;
the diagnosis then simulates it as if it were not there. Signature files are not packed: they are
recomputed from the runs without simulating.
"""
from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import tarfile
import tempfile
from pathlib import Path

from demcal.errors import UserError

KEPT = ("result.json", "compression.csv", "bending.csv", "yade/particles.csv")
BENDING_COLUMNS = ("displacement_m", "stress_Pa")  # what demcal.diagnose.simulated.bending_curve reads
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
        return yade_runner.scripts_fingerprint(Path(tmp) / "yade_scripts")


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


def _slim(name: str, src: Path) -> bytes:
    """The bytes kept of one file: result.json with its code identity, bending.csv cut to the
    columns the diagnosis reads (the other fields' text dropped, the kept ones unchanged), the rest
    as they are."""
    data = src.read_bytes()
    if name != "bending.csv":
        return data
    rows = list(csv.reader(io.StringIO(data.decode())))
    idx = [rows[0].index(c) for c in BENDING_COLUMNS if c in rows[0]]
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows([[r[i] for i in idx] for r in rows if r])
    return out.getvalue().encode()


def _group(rel: Path) -> str:
    """Archive name of a run folder: its setting folder (the parent of seed_S), '/' as '__'."""
    return "__".join(rel.parent.parts) or "runs"


def _add(tar, name: str, data: bytes) -> None:
    info = tarfile.TarInfo(name)
    info.size, info.mtime = len(data), 0  # no times, owners or order from the disk: same runs, same bytes
    tar.addfile(info, io.BytesIO(data))


def pack(cache: Path, out: Path, *, code_commit: str | None = None, repo: Path | None = None,
         note: str = "") -> dict:
    """Write folder out: one tar.xz per setting (a setting's seeds together) and manifest.json;
    returns the manifest. Archives are byte-for-byte the same when their runs are, so a repacked
    folder changes in git only where runs were added. A run whose result.json does not name its
    code is stamped with code_commit's yade_scripts hash and this machine's math path when a
    commit is given (the caller vouches that the run was made from that commit, here), else left
    out."""
    from demcal.sim.yade_runner import math_path
    cache, out = Path(cache), Path(out)
    code = {"yade_scripts": commit_fingerprint(code_commit, repo or Path.cwd()), "math": math_path()} \
        if code_commit else None
    groups: dict[str, list] = {}
    unstamped, codes = [], {}
    for folder in run_folders(cache):
        result = json.loads((folder / "result.json").read_text())
        sim = result.setdefault("simulation", {})
        if not sim.get("code"):
            if code is None:
                unstamped.append(str(folder.relative_to(cache)))
                continue
            sim["code"] = dict(code)
            sim["code_source"] = f"stamped when packed: made from commit {code_commit} on this machine"
        key = json.dumps(sim["code"], sort_keys=True)
        codes[key] = codes.get(key, 0) + 1
        groups.setdefault(_group(folder.relative_to(cache)), []).append((folder, result))
    out.mkdir(parents=True, exist_ok=True)
    for group, runs in sorted(groups.items()):
        # written beside and then renamed over the old one: a reader (or a `git add` while a
        # benchmark repacks) sees the old archive or the new one, never half of one (2026-12-24)
        part = out / f"{group}.tar.xz.part"
        with tarfile.open(part, "w:xz") as tar:
            for folder, result in runs:
                rel = folder.relative_to(cache).as_posix()
                for name in KEPT:
                    if name == "result.json":
                        _add(tar, f"{rel}/{name}", (json.dumps(result, indent=1) + "\n").encode())
                    elif (folder / name).is_file():
                        _add(tar, f"{rel}/{name}", _slim(name, folder / name))
        os.replace(part, out / f"{group}.tar.xz")
    manifest = {"runs": sum(len(r) for r in groups.values()), "archives": len(groups), "code": codes,
                "left_out_unrecorded_code": unstamped, "note": note}
    (out / f"{MANIFEST}.part").write_text(json.dumps(manifest, indent=1) + "\n")
    os.replace(out / f"{MANIFEST}.part", out / MANIFEST)
    return manifest


def unpack(archives: Path, cache: Path, *, log=print) -> dict:
    """Add the runs of every archive in folder `archives` to cache: {'added', 'kept' (already
    there), 'other_code'}."""
    from demcal.sim.yade_runner import code_identity
    archives, cache = Path(archives), Path(cache)
    if not (archives / MANIFEST).is_file():
        raise UserError(f"{archives}: not a run archive folder of `demcal cache pack` (no {MANIFEST})")
    now = code_identity()
    counts = {"added": 0, "kept": 0, "other_code": 0}
    for path in sorted(archives.glob("*.tar.xz")):
        try:
            tar = tarfile.open(path, "r:xz")
        except (tarfile.TarError, OSError) as exc:
            raise UserError(f"{path}: not a run archive of `demcal cache pack` ({exc})") from exc
        with tar:
            results = {m.name[:-len("/result.json")]: m for m in tar.getmembers()
                       if m.isfile() and m.name.endswith("/result.json") and "/yade/" not in m.name + "/"}
            for rel, m in sorted(results.items()):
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
                        data = tar.extractfile(f"{rel}/{name}").read()
                    except KeyError:
                        continue
                    (target / name).parent.mkdir(parents=True, exist_ok=True)
                    (target / name).write_bytes(data)
                (target / "result.json").write_text(json.dumps(result, indent=1) + "\n")  # last: marks it done
                counts["added"] += 1
    log(f"run archives {archives}: {counts['added']} run(s) added to {cache}, {counts['kept']} already there, "
        f"{counts['other_code']} made by other simulation code or math path (left out; here {now})")
    return counts
