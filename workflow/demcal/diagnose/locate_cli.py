"""`demcal locate`: where, segment by segment, the simulation misses the recordings.

    demcal locate --recordings DIR --out OUT --runs RUN_DIR [RUN_DIR ...]
    demcal locate --recordings DIR --out OUT --config FILE --profile NAME --seeds N [--levels FILE]

Simulated side: existing run folders of `demcal repose` / `demcal bending` (told apart by their
files), or N seeds of each test the recordings need, simulated at the levels (cached in
--runs-cache, default OUT/runs). Every input is checked before any simulation runs.
Writes OUT/located.json, OUT/located.csv (one row per statistical test), OUT/summary.txt (the
plain-words sentences) and figures (pile.png, curves.png, scalars.png: those that apply).
"""
from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from demcal.errors import UserError
from demcal.files import write_json_atomic

CSV_COLUMNS = ["test", "segment", "test_kind", "statistic", "p_value", "p_adjusted", "flagged", "direction",
               "sim_mean", "rec_mean", "difference", "se", "df", "unit", "n_sim", "n_rec", "noise", "words"]


def add_arguments(p):
    p.add_argument("--recordings", required=True, help="recordings folder (recordings.yaml; docs/recordings.md)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--runs", nargs="+", default=None, metavar="RUN_DIR",
                   help="simulated run folders (demcal repose / demcal bending --out) to compare with")
    p.add_argument("--config", default=None, help="study config to simulate with (instead of --runs)")
    p.add_argument("--profile", default=None, help="fidelity profile of the simulations (with --config)")
    p.add_argument("--seeds", type=int, default=None, help="simulated seeds per test (with --config; >= 2)")
    p.add_argument("--seed-base", type=int, default=None, help="first seed (default 101; seeds base, base+1, ...)")
    p.add_argument("--levels", default=None,
                   help="JSON file whose 'calibrated' mapping gives the factor levels (e.g. results/calibrated/levels.json)")
    p.add_argument("--tests", nargs="+", choices=("repose", "bending"), default=None,
                   help="with --config: simulate only these tests (default: every test the recordings hold)")
    p.add_argument("--runs-cache", default=None, help="where simulated runs go and are reused (default OUT/runs)")
    p.add_argument("--alpha", type=float, default=0.05, help="family-wise error rate of the correction (default 0.05)")


def _check_mode(args) -> None:
    sim_opts = [o for o in ("config", "profile", "seeds", "levels", "seed_base", "runs_cache", "tests")
                if getattr(args, o) is not None]
    if args.runs is not None and sim_opts:
        raise UserError(f"--runs and --{sim_opts[0].replace('_', '-')} exclude each other: compare with existing "
                        "runs (--runs) or simulate them (--config --profile --seeds)")
    if args.runs is None:
        if args.profile is None or args.seeds is None:
            raise UserError("give the simulated side: --runs RUN_DIR ... (existing runs), or "
                            "--profile NAME --seeds N [--config FILE --levels FILE] to simulate them")
        if args.seeds < 2:
            raise UserError(f"--seeds {args.seeds}: the seed noise needs at least 2 seeds")
    if not 0 < args.alpha < 1:
        raise UserError(f"--alpha {args.alpha}: give a level between 0 and 1, e.g. 0.05")


def _given_runs(paths, log) -> dict[str, list[Path]]:
    from demcal.diagnose.simulated import check_one_setting, run_kind
    if not paths:
        raise UserError("--runs: no run folder given")
    out: dict[str, list[Path]] = {}
    for p in paths:
        out.setdefault(run_kind(Path(p)), []).append(Path(p))
    for kind, folders in out.items():
        check_one_setting(folders, kind)
    log("given runs: " + ", ".join(f"{len(v)} {k}" for k, v in out.items()))
    return out


def _simulated_runs(args, rec, log) -> dict[str, list[Path]]:
    from demcal.config import load_config
    from demcal.diagnose.build import needs
    from demcal.diagnose.simulate import BASE_SEED, ensure_runs, plan, seeds
    from demcal.sim.options import levels_file
    cfg = load_config(args.config)
    levels = levels_file(args.levels) if args.levels else {}
    kinds = needs(rec) & set(args.tests or needs(rec))
    if not kinds:
        raise UserError(f"{rec.folder}: nothing to simulate for (no pile, compression or bending recorded)")
    seed_list = seeds(args.seeds, BASE_SEED if args.seed_base is None else args.seed_base)
    cache = Path(args.runs_cache) if args.runs_cache else Path(args.out) / "runs"
    runs_plan = plan(kinds, cfg, args.profile, seed_list, levels, cache)  # refusals before any run
    log(f"plan: {', '.join(sorted(kinds))} x seeds {seed_list[0]}..{seed_list[-1]}; "
        f"{sum(c for *_, c in runs_plan)} cached, {sum(not c for *_, c in runs_plan)} to simulate")
    return ensure_runs(runs_plan, cfg, args.profile, levels, log=log)


def _photo_pixel_size(rec) -> float | None:
    """Simulated piles are rendered at the photos' pixel size, so both are measured at one resolution."""
    if not rec.photos:
        return None
    return float(pd.Series([p.pixel_size_m for p in rec.photos]).median())


def _write_outputs(out: Path, rows, text, built, rec, repose, bending) -> list[Path]:
    from demcal.diagnose import figures
    out.mkdir(parents=True, exist_ok=True)
    write_json_atomic(out / "located.json", {
        "recordings": rec.folder, "recorded": rec.what(),
        "simulated": {"repose": [r.folder for r in repose], "bending": [b.folder for b in bending]},
        "not_compared": built.skipped, "cautions": built.cautions, "summary": text, "rows": rows})
    df = pd.DataFrame(rows)
    df[[c for c in CSV_COLUMNS if c in df.columns]].to_csv(out / "located.csv", index=False, float_format="%.6g")
    (out / "summary.txt").write_text("\n".join(text + [f"Caution: {c}." for c in built.cautions]
                                               + [f"Not compared: {s}." for s in built.skipped]) + "\n")
    figs = []
    if rec.photos:
        figs.append(figures.pile_figure([r.profile for r in repose], [p.profile for p in rec.photos], rows,
                                        out / "pile.png"))
    if rec.compression_curves or rec.bending_curves:
        figs.append(figures.curves_figure(bending, rec.compression_curves, rec.bending_curves, rows, out / "curves.png"))
    scalars = [s for s in built.segments if s.sim_curve is None and len(s.rec) >= 1
               and s.name in ("repose angle", "strength")]
    if scalars:
        figs.append(figures.scalars_figure(scalars, rows, out / "scalars.png"))
    return figs


def located(rec, folders: dict[str, list[Path]], *, alpha: float = 0.05, log=print):
    """(rows, summary sentences, Built, repose runs, bending runs) of the recordings against these
    run folders: the simulated piles rendered at the photos' pixel size, every segment tested."""
    from demcal.diagnose.build import build_segments, check_runs
    from demcal.diagnose.locate import locate, summary
    from demcal.diagnose.simulated import load_bending_run, load_repose_run
    check_runs(rec, len(folders.get("repose", [])), len(folders.get("bending", [])))
    px = _photo_pixel_size(rec)
    log("measuring the simulated runs" + (f" (piles rendered at {px * 1e3:.3g} mm/px, the photos' scale)" if px else ""))
    repose = [load_repose_run(f, pixel_size_m=px) for f in folders.get("repose", [])]
    bending = [load_bending_run(f) for f in folders.get("bending", [])]
    built = build_segments(rec, repose, bending)
    for s in built.skipped:
        log(f"not compared: {s}")
    for c in built.cautions:
        log(f"caution: {c}")
    log(f"testing {len(built.segments)} segments")
    rows = locate(built.segments, alpha=alpha)
    return rows, summary(rows), built, repose, bending


def print_rows(rows, text, built) -> None:
    for r in rows:
        print(f"{r['test']:<12} {r['segment']:<28} {r['test_kind']:<22} stat {r['statistic']:>8.3g}  "
              f"p {r['p_value']:.3g}  p_adj {r['p_adjusted']:.3g}  {'FLAGGED' if r['flagged'] else '-':<7} "
              f"{r['direction']}")
    print("\n".join(text + [f"Caution: {c}." for c in built.cautions]))


def run(args) -> int:
    from demcal.diagnose.simulate import stderr_log as log
    from demcal.recordings.load import load_recordings

    _check_mode(args)
    log(f"reading recordings {args.recordings}")
    rec = load_recordings(args.recordings)  # every bad recording refused here, before any simulation
    log("recorded: " + "; ".join(rec.what()))
    if args.runs is not None:
        folders = _given_runs(args.runs, log)
    else:
        folders = _simulated_runs(args, rec, log)
    rows, text, built, repose, bending = located(rec, folders, alpha=args.alpha, log=log)
    out = Path(args.out)
    figs = _write_outputs(out, rows, text, built, rec, repose, bending)
    log(f"wrote {out / 'located.json'}, located.csv, summary.txt, " + ", ".join(f.name for f in figs))
    print_rows(rows, text, built)
    return 0


def rows_of(path: Path) -> list[dict]:
    """The rows of a located.json (for reports and tests)."""
    return json.loads(Path(path).read_text())["rows"]
