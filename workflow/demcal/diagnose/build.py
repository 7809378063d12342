"""The segments of every test the recordings hold, from the recordings and the simulated runs.

pile photos      -> pile_segments (toe, flanks, crest, curvature, roughness, overhangs)
pile angle       -> one scalar segment (the angle the calibration targets)
compression curves, bending curves -> compression_segments, bending_segments; with as_logged the
                    simulated curves are first sampled as the recordings' logger sampled the
                    recorded ones (demcal.diagnose.logger: the sampling's own bias on both sides)
bending strength -> one scalar segment, unless bending curves are recorded (their 'peak' segment is
                    the same quantity; testing it twice would only weaken the correction)
Recorded scalars without a simulated counterpart are listed in `skipped`, never silently dropped.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from demcal.diagnose.bending import bending_segments
from demcal.diagnose.compression import compression_segments, springback_unresolved
from demcal.diagnose.locate import scalar_segment
from demcal.diagnose.logger import bending_as_logged, compression_as_logged
from demcal.diagnose.pile import pile_segments
from demcal.diagnose.segments import Segment
from demcal.diagnose.simulated import BendingRun, ReposeRun
from demcal.errors import UserError
from demcal.recordings.load import Recordings


@dataclass
class Built:
    segments: list[Segment] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)  # recorded things not compared, and why
    cautions: list[str] = field(default_factory=list)  # compared, but read the rows with this in mind


def needs(rec: Recordings) -> set[str]:
    """The simulated run kinds the recordings call for."""
    out = set()
    if rec.photos or rec.angle_deg is not None:
        out.add("repose")
    if rec.compression_curves or rec.bending_curves or rec.bending_strength_Pa is not None:
        out.add("bending")
    return out


def check_runs(rec: Recordings, n_repose: int, n_bending: int) -> None:
    """A test compared needs >= 2 simulated runs of its kind (the seed noise); a test with no run
    at all is left out (and said so), but nothing compared at all is an error."""
    given = {"repose": n_repose, "bending": n_bending}
    for kind in needs(rec):
        if given[kind] == 1:
            raise UserError(f"1 simulated {kind} run given; the seed noise needs at least 2 "
                            f"(add {kind} run folders to --runs, or simulate with --config/--seeds)")
    if not any(given[k] for k in needs(rec)):
        want = " and ".join(sorted(needs(rec))) or "none"
        raise UserError(f"{rec.folder}: no simulated run of the kind these recordings need ({want}); "
                        f"given {n_repose} repose and {n_bending} bending run(s)")


# The simulated curves sampled as the recordings' logger sampled the recorded ones (on since
# 2026-12-25; docs/diagnosis.md, "The simulation seen through the recordings' logger"). False
# compares the curves as YADE wrote them: the diagnoses kept before that date were made so.
AS_LOGGED = True


def build_segments(rec: Recordings, repose: list[ReposeRun], bending: list[BendingRun], *,
                   as_logged: bool | None = None) -> Built:
    check_runs(rec, len(repose), len(bending))
    as_logged = AS_LOGGED if as_logged is None else as_logged
    out = Built()
    if repose:
        out.segments += _pile(rec, repose)
    elif "repose" in needs(rec):
        out.skipped.append("pile: no simulated repose run given")
    if bending:
        built = _bending(rec, bending, as_logged)
        out.segments += built.segments
        out.skipped += built.skipped
        out.cautions += built.cautions
    elif "bending" in needs(rec):
        out.skipped.append("compression/bending: no simulated bending run given")
    out.skipped += [f"scalars.{k}: no simulated counterpart in the run results yet" for k in rec.scalars]
    return out


def _pile(rec: Recordings, repose: list[ReposeRun]) -> list[Segment]:
    out = []
    if rec.photos:
        out += pile_segments([r.profile for r in repose], [p.profile for p in rec.photos])
    if rec.angle_deg is not None:
        out.append(scalar_segment("pile", "repose angle", "angle of repose (cylinder lifting)", "deg",
                                  [r.angle_deg for r in repose], rec.angle_deg))
    return out


def _bending(rec: Recordings, bending: list[BendingRun], as_logged: bool) -> Built:
    out = Built()
    sim_c, sim_b = [b.compression for b in bending], [b.bending for b in bending]
    if as_logged:  # with no recorded curve of a kind there is no step to read: those stay as written
        sim_c = compression_as_logged(sim_c, rec.compression_curves)
        sim_b = bending_as_logged(sim_b, rec.bending_curves)
    if rec.compression_curves:
        out.segments += compression_segments(sim_c, rec.compression_curves)
        profiles = sorted({str(b.profile) for b in bending} - {"paper"})
        if profiles:
            # a reduced profile presses a smaller, softer mat: its newtons and millimetres are not the lab's
            out.cautions.append(f"the compression runs are at profile {', '.join(profiles)}, whose mould size and "
                                "stiffness are scaled (docs/profiles-and-convergence.md): loading slope, peak force "
                                "and springback compare with a lab curve only at profile 'paper'; the hold decay "
                                "and the unloading slope are relative to the force and compare at any profile")
        step = springback_unresolved(rec.compression_curves)
        if step is not None:
            out.cautions.append(f"springback: the recorded mats are free within about one logged step of unloading "
                                f"({step * 1e3:.3g} mm of ram travel), so the recordings cannot resolve it and its "
                                "agreement with the simulation says nothing about the material")
    if rec.bending_curves:
        out.segments += bending_segments(sim_b, rec.bending_curves)
        if rec.bending_strength_Pa is not None:
            out.skipped.append("bending.strength_Pa: not tested on its own, the bending curves' 'peak' segment is it")
    elif rec.bending_strength_Pa is not None:
        out.segments.append(scalar_segment("bending", "strength", "bending strength (peak stress)", "Pa",
                                           [b.strength_Pa for b in bending], rec.bending_strength_Pa))
    return out
