"""What ``gearsheet pair`` computes, says and writes.

Order: every output path is checked, both gears built (bad input: one line, exit 2, nothing
written), then the mesh proof runs on the as-cut parts (:mod:`generator.pair`).  The report goes
to stdout (text, or one JSON object with --json), warnings to stderr.  If the proof fails
(the parts overlap, or the play leaves its bounds for a reason other than interference) the
command exits 3 and writes nothing, unless --force.

Cut files hold both gears side by side, gear 1's centre at the origin and gear 2's a whole number
of plotter units to its right (so its vertices round exactly as they do in the proof), spaced by
``spacing_in`` of template/plotter.toml between the cut tip circles; --plate adds a mounting plate
below them, a rectangle with a margin of the same spacing around both tip circles and two shaft
holes at the centre distance.  Holes come before outlines (``drawing.combine``).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from .cli import EXIT_CHECK_FAILED, number, write_options
from .drawing import Contour, Drawing, Piece, combine
from .gear import gear_drawing, hole_contour, sampling_budget
from .geometry import Array, Gear, build
from .output import Render, check_paths, write_all
from .pair import (
    OVERLAP_AREA_TOL,
    MeshCheck,
    Pair,
    Verdict,
    as_cut_outline,
    check_mesh,
    judge,
    pair_of,
)
from .pair_picture import MeshPicture, write_gif, write_png
from .params import TEETH_MAX, GearParams
from .plotter import plotter
from .report import drawing_render, summary
from .writers import DRAWING_FORMATS, WriteOptions

PICTURE_FORMATS = (".png", ".gif")
PAIR_FORMATS = [*(e for e in DRAWING_FORMATS if e != ".png"), *PICTURE_FORMATS, ".xlsx"]


def run_pair(p1: GearParams, p2: GearParams, args: argparse.Namespace) -> int:
    paths = check_paths(args.output, PAIR_FORMATS)
    exts = [p.suffix.lower() for p in paths]
    g1, g2 = build(p1), build(p2)
    pair = pair_of(g1, g2)
    if args.plate:
        for p in (p1, p2):
            if p.shaft <= 0:
                raise p.error("shaft", p.shaft, "a shaft diameter above 0 for each gear",
                              reason="--plate needs the holes' sizes")
    opts = write_options(args, p1)
    max_teeth = _workbook_teeth(p1, p2, args) if ".xlsx" in exts else 0
    d1, d2 = gear_drawing(g1), gear_drawing(g2)
    parts = (as_cut_outline(g1, d1), as_cut_outline(g2, d2))
    check = check_mesh(pair, *parts)
    verdict = judge(pair, check)
    facts = PairFacts(pair, d1, d2, check, verdict)
    writes = not verdict.failed or args.force
    warnings = facts.warnings()
    for w in warnings:
        print(f"warning: {w}", file=sys.stderr)
    if args.json:
        written = [str(p) for p in paths] if writes else []
        print(json.dumps(facts.as_json(written), indent=2, allow_nan=False))
    else:
        print("\n".join(facts.lines()))
    if not writes:
        print(f"gearsheet: error: mesh check failed: {facts.failure()}; nothing written "
              "(--force writes the files anyway)", file=sys.stderr)
        return EXIT_CHECK_FAILED
    if verdict.failed:
        print(f"warning: mesh check failed: {facts.failure()}; writing anyway (--force)",
              file=sys.stderr)
    jobs = pair_jobs(facts, parts, paths, opts, args.plate, max_teeth)
    write_all(jobs)
    if not args.json:
        for path in paths:
            print(f"wrote {path}")
    return 0


def _workbook_teeth(p1: GearParams, p2: GearParams, args: argparse.Namespace) -> int:
    """Tooth column sets for the workbook: enough for the larger gear (as ``gear`` decides)."""
    from .workbook import check_max_teeth

    # checked against the larger gear only, so a refusal states the range that is allowed
    larger = p2 if p2.n > p1.n else p1
    max_teeth = number("--max-teeth", args.max_teeth,
                       f"a whole number from {larger.n} (the gear's teeth) to {TEETH_MAX}")
    return check_max_teeth(larger, max_teeth)


# ---- the cut file -------------------------------------------------------------------------------
def side_by_side(pair: Pair, d1: Drawing, d2: Drawing, plate: bool) -> Drawing:
    g1, g2 = pair.g1, pair.g2
    pl = plotter()
    u = pl.units_per_inch
    gap = math.ceil((g1.ra_c + pl.spacing_in + g2.ra_c) * u) / u
    parts = [d1, d2.moved(shift=(gap, 0.0))]
    if plate:
        parts.append(plate_drawing(pair))
    return combine(parts, f"{pair_title(pair)}, side by side" + (" with plate" if plate else ""))


def plate_drawing(pair: Pair) -> Drawing:
    """A rectangle with a margin of ``spacing_in`` around both tip circles (in mesh) and the two
    shaft holes C apart, placed ``spacing_in`` below the gears, its left edge under gear 1's.

    The path runs half the kerf outside the rectangle (sharp corners) and inside the holes."""
    g1, g2 = pair.g1, pair.g2
    m = plotter().spacing_in
    dk = g1.delta
    rmax = max(g1.ra, g2.ra)
    x0, x1 = -g1.ra - m - dk, pair.C + g2.ra + m + dk
    half = rmax + m + dk
    # hole centres at y = 0 in the plate's frame; the plate's top edge goes under both gears
    dy = -(max(g1.ra_c, g2.ra_c) + m + half)
    dx = -g1.ra_c - x0
    corners = [(x0, half), (x1, half), (x1, -half), (x0, -half)]
    pieces = tuple(_line_piece(corners[i], corners[(i + 1) % 4]) for i in range(4))
    budget = sampling_budget(g1.params.tolerance)
    holes = [hole_contour(g1.rh_c, budget),
             hole_contour(g2.rh_c, budget).moved(shift=(pair.C, 0.0))]
    contours = (*holes, Contour(pieces, "plate"))
    return Drawing(tuple(c.moved(shift=(dx, dy)) for c in contours), "mounting plate")


def _line_piece(a: tuple[float, float], b: tuple[float, float]) -> Piece:
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)

    def line(s: Array) -> Array:
        pts: Array = pa + np.asarray(s, dtype=float)[..., None] * (pb - pa)
        return pts

    return Piece("line", line, np.array([0.0, 1.0]))


def pair_title(pair: Pair) -> str:
    g1, g2 = pair.g1, pair.g2
    prm = g1.params
    return (f"{g1.N} + {g2.N} teeth, diametral pitch {g1.P:g}/in (module {25.4 / g1.P:.4g} mm), "
            f"pressure angle {prm.pressure_angle:g} deg, C = {prm.fmt(pair.C)}")


def pair_jobs(facts: PairFacts, parts: tuple[Array, Array], paths: list[Path],
              opts: WriteOptions, plate: bool, max_teeth: int) -> list[tuple[Path, Render]]:
    pair = facts.pair
    exts = [p.suffix.lower() for p in paths]
    cut = None
    if any(e in DRAWING_FORMATS and e != ".png" for e in exts):
        cut = side_by_side(pair, facts.d1, facts.d2, plate)
    holes = (pair.g1.params.shaft / 2, pair.g2.params.shaft / 2)
    picture = MeshPicture(pair, parts, holes, opts.units, tuple(facts.picture_notes()))
    title = pair_title(pair)
    jobs: list[tuple[Path, Render]] = []
    for path, ext in zip(paths, exts, strict=True):
        render: Callable[[BinaryIO], None]
        if ext == ".xlsx":
            from .workbook import write_workbook

            render = partial(write_workbook, params=pair.g1.params, max_teeth=max_teeth,
                             pair_with=pair.g2.params)
        elif ext == ".png":
            render = partial(write_png, picture=picture, title=title)
        elif ext == ".gif":
            render = partial(write_gif, picture=picture,
                             title=f"{pair.g1.N} + {pair.g2.N} teeth, C = {facts.f(pair.C)}")
        else:
            assert cut is not None
            render = drawing_render(cut, ext, opts)
        jobs.append((path, render))
    return jobs


# ---- the report ---------------------------------------------------------------------------------
class PairFacts:
    """Everything the report says, in the command's length unit."""

    def __init__(self, pair: Pair, d1: Drawing, d2: Drawing, check: MeshCheck,
                 verdict: Verdict) -> None:
        self.pair, self.d1, self.d2, self.check, self.verdict = pair, d1, d2, check, verdict
        self.prm = pair.g1.params
        self._gear_summaries = [summary(pair.g1, d1), summary(pair.g2, d2)]

    def f(self, inches: float) -> str:
        return self.prm.fmt(inches)

    def area(self, in2: float) -> str:
        k = self.prm.units.per_inch
        return f"{in2 * k * k:.3g} {self.prm.units.name}^2"

    def lines(self) -> list[str]:
        pair, check, f = self.pair, self.check, self.f
        g1, g2 = pair.g1, pair.g2
        c1, c2 = pair.tip_clearance
        lo, hi = check.bounds
        drive, coast = check.play_min
        out = [
            f"pair: {pair_title(pair)}",
            f"  centre distance  {f(pair.C)}  ((N1 + N2) / 2P)",
            f"  ratio            {pair.ratio:.6g}  (N2 / N1: gear 2 turns {1 / pair.ratio:.6g} "
            "times as fast as gear 1, the other way)",
            f"  contact ratio    {pair.contact_ratio:.4f}",
            f"  tip clearance    {f(c1)} (gear 1's tips to gear 2's root), "
            f"{f(c2)} (gear 2's tips to gear 1's root)",
        ]
        for i, g in enumerate((g1, g2)):
            status = ("past the interference point by " + f(pair.overrun(g))
                      if pair.overrun(g) > 0 else "on the mate's involutes")
            out.append(f"  gear {i + 1} tips      diameter {f(2 * g.ra)}, largest on the mate's "
                       f"involutes {f(2 * pair.tip_limit(g))}: {status}")
        for i, (lines, _) in enumerate(self._gear_summaries):
            out.append(lines[0].replace("gear:", f"gear {i + 1}:", 1))
            out.extend(lines[1:])
        k = len(check.steps)
        out += [
            f"mesh check on the parts as cut ({k} positions through one tooth of gear 1, "
            f"{math.degrees(g1.S):.4g} deg; kerf {f(self.prm.kerf)}, plotter units)",
            f"  overlap          {self.area(check.overlap_max)} at most "
            f"(tolerance {self.area(OVERLAP_AREA_TOL)})",
            f"  backlash         {f(check.backlash_min)} to {f(check.backlash_max)}  "
            f"(circular, at the pitch circle; design {f(check.design)}, "
            f"allowed {f(lo)} to {f(hi)})",
            f"  play             drive side from {f(drive)}, coast side from {f(coast)}",
            f"  result           {self.result()}",
        ]
        return out

    def result(self) -> str:
        v = self.verdict
        if v.failed:
            return "FAILED: " + self.failure()
        if v.interference:
            return "meshes, with interference (see warnings)"
        return "meshes: no overlap, backlash within bounds"

    def failure(self) -> str:
        v, check, f = self.verdict, self.check, self.f
        lo, hi = check.bounds
        if v.binds:
            worst = max(check.steps, key=lambda s: s.overlap)
            return (f"the cut parts overlap by up to {self.area(worst.overlap)} (gear 1 turned "
                    f"{math.degrees(worst.alpha):.3g} deg): these gears would bind")
        if v.too_tight:
            return (f"the backlash falls to {f(check.backlash_min)}, below the allowed "
                    f"{f(lo)}, and no tips reach past the interference point")
        return f"the backlash reaches {f(check.backlash_max)}, above the allowed {f(hi)}"

    def warnings(self) -> list[str]:
        pair, check, v, f = self.pair, self.check, self.verdict, self.f
        out = [f"gear {i + 1}: {w}" for i, (_, ws) in enumerate(self._gear_summaries) for w in ws]
        lo = check.bounds[0]
        for i, (g, mate) in enumerate(((pair.g1, 2), (pair.g2, 1))):
            if pair.overrun(g) <= 0:
                continue
            text = (f"gear {i + 1}'s tips run {f(pair.overrun(g))} past the interference point "
                    f"on the line of action: tip diameter {f(2 * g.ra)}, but only up to "
                    f"{f(2 * pair.tip_limit(g))} (2 sqrt(rb{i + 1}^2 + (C sin phi)^2)) stays on "
                    f"gear {mate}'s involutes; ")
            if v.binds:
                text += f"on the cut parts they dig into gear {mate}'s radial flanks and bind"
            elif v.interference:
                text += (f"on the cut parts they meet gear {mate}'s radial flanks before the "
                         f"involutes touch: the backlash falls to {f(check.backlash_min)} "
                         f"(design {f(check.design)}, allowed from {f(lo)})")
            else:
                text += (f"on the cut parts the backlash stays within its allowed band "
                         f"({f(check.backlash_min)} to {f(check.backlash_max)}), so any touch on "
                         f"gear {mate}'s radial flanks is within the tolerance")
            out.append(text)
        return out

    def picture_notes(self) -> list[str]:
        pair, check, f = self.pair, self.check, self.f
        return [
            f"ratio {pair.ratio:.4g}, contact ratio {pair.contact_ratio:.3f}",
            f"backlash on the cut parts {f(check.backlash_min)} to {f(check.backlash_max)} "
            f"(design {f(check.design)})",
        ]

    def as_json(self, outputs: list[str]) -> dict[str, Any]:
        pair, check, v, prm = self.pair, self.check, self.verdict, self.prm
        g1, g2 = pair.g1, pair.g2
        k = prm.units.per_inch

        def length(inches: float) -> float:
            return _num(inches * k)

        def both(fn: Callable[[Gear], float]) -> list[float]:
            return [length(fn(g1)), length(fn(g2))]

        lo, hi = check.bounds
        drive, coast = check.play_min
        return {
            "units": prm.units.name,
            "teeth": [g1.N, g2.N],
            "diametral_pitch": _num(g1.P),
            "module_mm": _num(25.4 / g1.P),
            "pressure_angle": _num(prm.pressure_angle),
            "center_distance": length(pair.C),
            "ratio": _num(pair.ratio),
            "contact_ratio": _num(pair.contact_ratio),
            "tip_clearance": [length(c) for c in pair.tip_clearance],
            "pitch_diameter": both(lambda g: g.D),
            "tip_diameter": both(lambda g: 2 * g.ra),
            "base_diameter": both(lambda g: g.D_B),
            "root_diameter": both(lambda g: g.D_R),
            "tip_diameter_limit": both(lambda g: 2 * pair.tip_limit(g)),
            "tip_overrun": both(pair.overrun),
            "undercut": [g1.N < g1.undercut_teeth, g2.N < g2.undercut_teeth],
            "kerf": length(prm.kerf),
            "backlash_design": length(check.design),
            "backlash_allowed": [length(lo), length(hi)],
            "backlash_min": length(check.backlash_min),
            "backlash_max": length(check.backlash_max),
            "play_drive_min": length(drive),
            "play_coast_min": length(coast),
            "overlap_max": _num(check.overlap_max * k * k),
            "overlap_tolerance": _num(OVERLAP_AREA_TOL * k * k),
            "positions": len(check.steps),
            "turned_deg": _num(math.degrees(g1.S)),
            "interference": v.interference,
            "binds": v.binds,
            "check_passed": not v.failed,
            "warnings": self.warnings(),
            "outputs": outputs,
        }


def _num(x: float) -> float:
    """Nine significant digits: stable text, far finer than any cut."""
    if not math.isfinite(x):
        raise ValueError(f"non-finite value in the pair report: {x}")
    return float(f"{x:.9g}")

