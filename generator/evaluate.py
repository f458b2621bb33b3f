"""``gearsheet eval``: recalculate a saved workbook, check it against the numpy model, cut from it.

1. Read the workbook as the user saved it (generator.xlsx_reader: untrusted input).
2. Recalculate every formula ourselves, never trusting cached values (generator.engine, or
   formulas' ExcelModel with ``--engine model``, the slow independent baseline).
3. Take the inputs from their cells and build the numpy model for them (generator.columns).
4. Compare every cell of the layout with it; check every formula is the layout's formula;
   where the file carries cached values (saved by Excel or LibreOffice), compare those too.
5. Assemble the gear from the evaluated cells and write it through the cut-file writers.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from .columns import base_columns, derived_values, outline_columns, tooth_columns
from .drawing import Contour, Drawing, Piece
from .engine import BLANK_TEXT, Grid, build_grids, evaluate
from .errors import GearsheetError
from .gear import drawing_deviation, sampling_budget
from .geometry import Array, Gear, build, rotate
from .layout import (
    Layout,
    SheetPlan,
    col_letter,
    load_layout,
    outline_sheet_columns,
    split_addr,
)
from .params import GearParams
from .sampling import deviation
from .xlsx_reader import EMPTY, NUMBER, TEXT, Book, r1c1_key, read_book

ABS_TOL = 1e-9  # inches (or radians, degrees): far below a plotter unit, far above float noise

_INPUT_FIELDS = {
    "phi_deg": "pressure_angle",
    "P": "diametral_pitch",
    "N": "teeth",
    "s": "shaft",
    "b_in": "backlash",
    "K": "kerf",
}


@dataclass
class ColumnResult:
    name: str
    cells: int
    worst: float
    tolerance: float
    first_bad: str = ""

    @property
    def ok(self) -> bool:
        return not self.first_bad


@dataclass
class Report:
    columns: list[ColumnResult] = field(default_factory=list)
    formula_problems: list[str] = field(default_factory=list)
    formula_cells: int = 0
    cached_compared: int = 0
    cached_problems: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return all(c.ok for c in self.columns) and not self.formula_problems \
            and not self.cached_problems


class Sheetful:
    """Values of the evaluated workbook by sheet name."""

    def __init__(self, grids: dict[str, Grid]) -> None:
        self.grids = grids

    def kind(self, sheet: str, r: int, c: int) -> int:
        g = self.grids[sheet.upper()]
        h, w = g.kind.shape
        return int(g.kind[r, c]) if 0 < r < h and 0 < c < w else EMPTY

    def value(self, sheet: str, r: int, c: int) -> Any:
        g = self.grids[sheet.upper()]
        k = self.kind(sheet, r, c)
        if k == NUMBER:
            return float(g.num[r, c])
        if k == BLANK_TEXT:
            return ""
        if k == EMPTY:
            return None
        return g.obj.get((r, c))

    def column(self, sheet: str, col: int, r0: int, n: int) -> tuple[Array, Array]:
        """Numbers of a column stretch (NaN where not a number) and their kinds."""
        g = self.grids[sheet.upper()]
        h, w = g.kind.shape
        rows = np.arange(r0, r0 + n)
        inside = (rows < h) & (col < w)
        rr = np.where(inside, rows, 0)
        kind = np.where(inside, g.kind[rr, min(col, w - 1)], EMPTY)
        num = np.where(kind == NUMBER, g.num[rr, min(col, w - 1)], np.nan)
        return num, kind


# ------------------------------------------------------------------------------ locating
def locate(book: Book, layout: Layout) -> tuple[Layout, SheetPlan]:
    """The layout this workbook was written with: its Nmax and rows, headers checked."""
    path = book.path
    if layout.sheet not in book.sheets:
        raise GearsheetError(path, "the file", f"a gearsheet workbook with a '{layout.sheet}' "
                             "sheet", reason=f"its sheets are {', '.join(book.sheet_order)}")
    sheet = book.sheets[layout.sheet]
    idx = sheet.index_of()
    texts = sheet.text
    nr, nc = split_addr(layout.status["nmax_cell"])[::-1]
    i = idx.get((nr, nc))
    if i is None or sheet.kind[i] != NUMBER:
        raise GearsheetError(f"{layout.sheet}!{layout.status['nmax_cell']}", "empty or text",
                             "the number of tooth columns (Nmax) the file was written with")
    nmax = int(sheet.num[i])
    probe = layout.sheet_for(nmax)

    def header(col: int) -> str | None:
        j = idx.get((layout.header_row, col))
        return texts.get(j) if j is not None else None

    for column in layout.columns:
        c = probe.col[column.key]
        if header(c) != column.header:
            raise GearsheetError(f"{layout.sheet}!{col_letter(c)}{layout.header_row}",
                                 repr(header(c)), f"the header '{column.header}'",
                                 reason="this is not a gearsheet workbook or its columns moved")
    last = probe.first_tooth_col + 6 * nmax - 1
    want = layout.tooth_columns[-1].header.format(n=nmax - 1)
    if header(last) != want:
        raise GearsheetError(f"{layout.sheet}!{col_letter(last)}{layout.header_row}",
                             repr(header(last)), f"the header '{want}' (Nmax = {nmax})",
                             reason="the tooth columns do not match the Nmax cell")
    # rows: the Angle (Deg) column runs down without gaps
    rows = 0
    while idx.get((layout.first_data_row + rows, 1)) is not None and \
            sheet.group[idx[(layout.first_data_row + rows, 1)]] >= 0:
        rows += 1
    if rows < 4:
        raise GearsheetError(f"{layout.sheet}!A{layout.first_data_row}", "no formulas",
                             "the Angle (Deg) column of formulas")
    lay = replace(layout, rows=rows)
    return lay, lay.sheet_for(nmax)


def read_inputs(vals: Sheetful, layout: Layout, nmax: int, tolerance: float) -> GearParams:
    """GearParams from the input cells, every message naming the cell."""
    names = {}
    got: dict[str, Any] = {}
    for inp in layout.inputs:
        fieldname = _INPUT_FIELDS[inp.key]
        cell = f"{layout.sheet}!{inp.cell} ({inp.label})"
        names[fieldname] = cell
        c, r = split_addr(inp.cell)
        v = vals.value(layout.sheet, r, c)
        if inp.key == "b_in" and (v is None or v == ""):
            got[fieldname] = None
            continue
        if inp.key == "K" and v is None:
            v = 0.0
        if isinstance(v, bool) or not isinstance(v, float) or not math.isfinite(v):
            shown = "empty" if v is None else v
            raise GearsheetError(cell, shown, _allowed(inp.key, nmax), reason="not a number")
        got[fieldname] = v
    n = got["teeth"]
    if n == int(n) and n > nmax:
        raise GearsheetError(names["teeth"], int(n), f"3 to {nmax} in this file",
                             reason=f"it has tooth columns for {nmax} teeth; regenerate it with "
                                    f"gearsheet gear --teeth {int(n)} ... --max-teeth {int(n)}")
    return GearParams(names=names, tolerance=tolerance, **got)


def _allowed(key: str, nmax: int) -> str:
    return {
        "phi_deg": "10 to 35 degrees",
        "P": "a positive number",
        "N": f"a whole number from 3 to {nmax}",
        "s": "0 or more inches, less than the root diameter",
        "b_in": "0 or more inches, or empty for Eq. 3-8",
        "K": "0 or more inches",
    }[key]


# ------------------------------------------------------------------------------ comparing
def _expected_cells(g: Gear, lay: Layout, plan: SheetPlan
                    ) -> list[tuple[str, str, int, int, Array]]:
    """(label, sheet, column, first row, expected values) for every stretch of the layout."""
    base = base_columns(g, lay)
    out: list[tuple[str, str, int, int, Array]] = []
    for column in lay.columns:
        out.append((column.header, lay.sheet, plan.col[column.key], plan.r0, base[column.key]))
    teeth = tooth_columns(g, lay, plan.nmax, base)
    for n in range(plan.nmax):
        for tc in lay.tooth_columns:
            key = f"{tc.key}{n}"
            out.append((tc.header.format(n=n), lay.sheet, plan.col[key], plan.r0, teeth[key]))
    outline = outline_columns(g, lay, plan.nmax, base)
    where = outline_sheet_columns(lay)
    for oc in lay.outline_columns + lay.profile_columns:
        out.append((f"{lay.outline_sheet}: {oc.header}", lay.outline_sheet, where[oc.key], 2,
                    outline[oc.key]))
    return out


def compare(vals: Sheetful, book: Book, g: Gear, lay: Layout, plan: SheetPlan) -> Report:
    rep = Report()
    dv = derived_values(g, lay)
    worst, first = 0.0, ""
    for d in lay.derived:
        if d.key not in dv:
            continue
        c, r = split_addr(d.cell)
        got = vals.value(lay.sheet, r, c)
        exp = dv[d.key]
        scalar_tol = ABS_TOL * max(1.0, abs(exp))
        err = abs(got - exp) if isinstance(got, float) else math.inf
        worst = max(worst, err)
        if not err <= scalar_tol and not first:
            first = _bad_cell(book, lay.sheet, r, c, got, exp)
    rep.columns.append(ColumnResult("derived values", len(dv), worst, ABS_TOL, first))
    groups: dict[str, ColumnResult] = {}
    for label, sheet, col, r0, want in _expected_cells(g, lay, plan):
        num, kind = vals.column(sheet, col, r0, len(want))
        blank_ok = np.isnan(want) & (kind == BLANK_TEXT)
        tol = ABS_TOL * np.maximum(1.0, np.abs(np.nan_to_num(want)))
        diff = np.where(blank_ok, 0.0, np.abs(num - want))
        diff = np.where(np.isnan(diff), np.inf, diff)
        bad = ~(diff <= tol)
        agg = _family(label)
        res = groups.setdefault(agg, ColumnResult(agg, 0, 0.0, ABS_TOL))
        res.cells += len(want)
        res.worst = max(res.worst, float(diff.max()) if len(diff) else 0.0)
        if bad.any() and not res.first_bad:
            k = int(np.flatnonzero(bad)[0])
            found = vals.value(sheet, r0 + k, col)
            res.first_bad = _bad_cell(book, sheet, r0 + k, col, found,
                                      None if np.isnan(want[k]) else float(want[k]))
    rep.columns.extend(groups.values())
    _check_formulas(book, vals.grids, lay, plan, rep)
    return rep


def _family(label: str) -> str:
    """T1X0, T1X1 ... are reported together as T1X*."""
    head = label.rstrip("0123456789")
    return head + "*" if head != label and head[:2] in ("T1", "T2", "CX", "CY") else label


def _formula_text(book: Book, sheet: str, r: int, c: int) -> str | None:
    """The cell's formula as written (A1 form), rebuilt from its group's anchor."""
    from .engine import shifted_text

    s = book.sheets.get(sheet)
    if s is None:
        return None
    hit = np.flatnonzero((s.rows == r) & (s.cols == c))
    if len(hit) == 0 or s.group[hit[0]] < 0:
        return None
    return "=" + shifted_text(book.groups[int(s.group[hit[0]])], r, c)


def _constant_text(book: Book, sheet: str, r: int, c: int) -> str:
    s = book.sheets.get(sheet)
    if s is None:
        return "empty"
    hit = np.flatnonzero((s.rows == r) & (s.cols == c))
    if len(hit) == 0:
        return "empty"
    i = int(hit[0])
    return repr(float(s.num[i])) if s.kind[i] == NUMBER else repr(s.text.get(i, ""))


def _bad_cell(book: Book, sheet: str, r: int, c: int, found: Any, expected: Any) -> str:
    f = _formula_text(book, sheet, r, c)
    shown = "empty" if found is None else repr(found)
    exp = '"" (blank)' if expected is None else repr(expected)
    return (f"{sheet}!{col_letter(c)}{r}: formula {f or '(none)'}; value {shown}; "
            f"numpy model {exp}")


def _check_formulas(book: Book, grids: dict[str, Grid], lay: Layout, plan: SheetPlan,
                    rep: Report) -> None:
    """Every layout cell holds the layout's formula (R1C1 keys compared), so a formula a user
    overwrote with a number, or edited by hand, is named even when its value happens to fit."""
    from .layout import outline_template, render_scalar, status_formula

    gid_of = {(g.sheet, g.key): i for i, g in enumerate(book.groups)}
    blocks: list[tuple[str, np.ndarray, int, str]] = []  # sheet, rows, column, A1 text at rows[0]

    def one(sheet: str, r: int, c: int, text: str) -> None:
        blocks.append((sheet, np.array([r]), c, text))

    for d in lay.derived:
        c, r = split_addr(d.cell)
        one(lay.sheet, r, c, render_scalar(lay, d.formula))
    sc, sr = split_addr(lay.status["cell"])
    one(lay.sheet, sr, sc, status_formula(lay, plan.nmax))
    for column in lay.columns:
        if not column.formula:
            continue
        c = plan.col[column.key]
        k = len(column.first)
        for i, f in enumerate(column.first):
            r = plan.r0 + i
            one(lay.sheet, r, c, plan.template(f, c).format(r=r, q=r - 1))
        rows = np.arange(plan.r0 + k, plan.r0 + plan.length(column))
        r = int(rows[0])
        blocks.append((lay.sheet, rows, c, plan.template(column.formula, c).format(r=r, q=r - 1)))
    rows = np.arange(plan.r0, plan.r0 + lay.rows)
    for n in range(plan.nmax):
        for tc in lay.tooth_columns:
            c = plan.col[f"{tc.key}{n}"]
            blocks.append((lay.sheet, rows, c, plan.template(tc.formula, c).format(
                r=plan.r0, q=plan.r0 - 1)))
    ocol = outline_sheet_columns(lay)
    for oc, n in [(c, plan.outline_length) for c in lay.outline_columns] + \
            [(c, plan.profile_length) for c in lay.profile_columns]:
        if oc.formula:
            blocks.append((lay.outline_sheet, np.arange(2, 2 + n), ocol[oc.key],
                           outline_template(lay, plan, oc.formula).format(r=2, q=1)))
    for sheet, rows, c, text in blocks:
        want = gid_of.get((sheet, r1c1_key(text.lstrip("="), int(rows[0]), c)), -2)
        grid = grids.get(sheet.upper())
        if grid is None:
            continue
        h, w = grid.gid.shape
        inside = (rows < h) & (c < w)
        got = np.full(len(rows), -1, np.int32)
        got[inside] = grid.gid[rows[inside], c]
        rep.formula_cells += len(rows)
        for k in np.flatnonzero(got != want).tolist():
            r = int(rows[k])
            where = f"{sheet}!{col_letter(c)}{r}"
            if got[k] < 0:
                rep.formula_problems.append(
                    f"{where}: holds {_constant_text(book, sheet, r, c)} where the layout has "
                    f"the formula {text if len(rows) == 1 else '(the column formula)'} "
                    "(overwritten?)")
            else:
                rep.formula_problems.append(
                    f"{where}: formula {_formula_text(book, sheet, r, c)} differs from the "
                    "layout's (edited by hand?)")
            if len(rep.formula_problems) >= 20:
                rep.formula_problems.append("... (first 20 shown)")
                return


def _check_cached(book: Book, vals: Sheetful, rep: Report) -> None:
    """Values Excel or LibreOffice cached in the file against our own evaluation."""
    for name, sheet in book.sheets.items():
        if not sheet.has_cached:
            continue
        f = sheet.group >= 0
        for i in np.flatnonzero(f & (sheet.kind != EMPTY)):
            r, c = int(sheet.rows[i]), int(sheet.cols[i])
            ours = vals.value(name, r, c)
            k = sheet.kind[i]
            cached: Any = float(sheet.num[i]) if k == NUMBER else sheet.text.get(int(i))
            rep.cached_compared += 1
            if _same(cached, ours):
                continue
            if len(rep.cached_problems) < 20:
                rep.cached_problems.append(
                    f"{name}!{col_letter(c)}{r}: cached {cached!r}, recalculated {ours!r}")


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float):
        return abs(a - b) <= ABS_TOL * max(1.0, abs(a))
    if isinstance(a, bool) or isinstance(b, bool):
        return bool(a) == bool(b) if isinstance(a, bool) and isinstance(b, bool) else False
    if a in (None, "") and b in (None, ""):
        return True
    return str(a) == str(b)


# ------------------------------------------------------------------------------ assembling
def _dedupe(pts: Array) -> Array:
    keep = np.ones(len(pts), bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)
    return pts[keep]


def assemble(vals: Sheetful, g: Gear, lay: Layout, plan: SheetPlan) -> Drawing:
    """The cut contours from the evaluated tooth and hole columns (not from numpy).  Each piece
    keeps its exact curve too, found from the cell values (string length from the radius, polar
    angle on a circle), so the deviation from the true profile can be measured."""
    budget = sampling_budget(g.params.tolerance)
    pieces: list[Piece] = []
    # Every tooth's cells are tooth 0's turned, so the cell rows chosen for tooth 0's flanks
    # serve all of them; drawing_deviation later measures every tooth all the same.
    chosen: dict[tuple[bool, int], np.ndarray] = {}
    for n in range(g.N):
        def col(key: str, n: int = n) -> Array:
            return vals.column(lay.sheet, plan.col[f"{key}{n}"], plan.r0, lay.rows)[0]

        t1 = _dedupe(np.stack([col("T1X"), col("T1Y")], axis=-1))
        t2 = _dedupe(np.stack([col("T2X"), col("T2Y")], axis=-1))[::-1]
        cc = _dedupe(np.stack([col("CX"), col("CY")], axis=-1))
        if not (np.isfinite(t1).all() and np.isfinite(t2).all() and np.isfinite(cc).all()):
            raise GearsheetError(f"{lay.sheet}!{col_letter(plan.col[f'T1X{n}'])}",
                                 "text or errors", "numbers in the tooth columns of every tooth")
        turn = n * g.S
        rad1 = np.hypot(*t1.T)
        tip = int(np.argmax(rad1 >= g.ra_c - 1e-9))
        pieces += _flank_pieces(g, t1[:tip + 1], turn, mirrored=False, budget=budget,
                                chosen=chosen)
        pieces.append(_arc_piece(t1[tip:], g.ra_c, budget))
        pieces += _flank_pieces(g, t2, turn, mirrored=True, budget=budget, chosen=chosen)
        pieces.append(_arc_piece(cc, g.rf_c, budget))
    contours = [Contour(tuple(pieces), "outline")]
    if g.rh_c > 0:
        hx = vals.column(lay.sheet, plan.col["HX"], plan.r0, 361)[0]
        hy = vals.column(lay.sheet, plan.col["HY"], plan.r0, 361)[0]
        hole = _arc_piece(np.stack([hx, hy], axis=-1), g.rh_c, budget, closed=True)
        contours.insert(0, Contour((hole,), "hole"))
    from .gear import describe

    circles = (
        ("tip", g.ra, "-"), ("pitch", g.r, "-."), ("base", g.rb, ":"), ("root", g.rf, "--"))
    from .drawing import Circle

    return Drawing(tuple(contours), describe(g) + " (from the workbook)",
                   tuple(Circle((0.0, 0.0), r, lab, st) for lab, r, st in circles))


def _flank_pieces(g: Gear, pts: Array, turn: float, mirrored: bool, budget: float,
                  chosen: dict[tuple[bool, int], np.ndarray]) -> list[Piece]:
    """Flank points root to tip (or tip to root when mirrored): the radial line A/E where the
    points sit below the involute's start, then the involute, thinned to the fewest cell points
    whose chords keep within the budget of the exact involute."""
    local = rotate(pts, -turn)
    rho = np.hypot(*local.T)
    start_r = math.hypot(g.rb, g.L_start)
    on_inv = rho >= start_r - 1e-9
    out: list[Piece] = []
    if mirrored:
        local, pts, rho, on_inv = local[::-1], pts[::-1], rho[::-1], on_inv[::-1]
    first = int(np.argmax(on_inv))
    if first > 0:
        seg = pts[first - 1:first + 1]
        out.append(_line_piece(seg))
    inv_pts = pts[first:]
    L = np.sqrt(np.maximum(rho[first:] ** 2 - g.rb**2, 0.0))

    def exact(Ls: Array) -> Array:
        xy = g.flank(Ls)
        if mirrored:
            xy = g.mirror(xy)
        return rotate(xy, turn)

    key = (mirrored, len(L))
    keep = chosen.get(key)
    if keep is None:
        keep = chosen[key] = _thin(exact, L, inv_pts, budget)
    piece = Piece("involute", exact, L[keep], fixed=inv_pts[keep])
    out.append(piece)
    if mirrored:
        out = [_reverse(p) for p in out[::-1]]
    return out


def _reverse(p: Piece) -> Piece:
    assert p.fixed is not None
    return Piece(p.kind, p.curve, p.ts[::-1].copy(), p.turn, p.shift, p.radius,
                 p.fixed[::-1].copy())


def _line_piece(seg: Array) -> Piece:
    a, b = seg[0], seg[1]

    def line(s: Array) -> Array:
        out: Array = a + np.asarray(s, float)[..., None] * (b - a)
        return out

    return Piece("line", line, np.array([0.0, 1.0]), fixed=seg.copy())


def _thin(exact: Any, ts: Array, pts: Array, budget: float) -> np.ndarray:
    """Indices of the fewest cell points (first and last kept) whose chords stay within the
    budget of the exact curve: greedy farthest reach, as for the model's own sampling, with the
    reach found by bisection (a chord's deviation grows as its far end moves on)."""
    n = len(ts)
    keep = [0]
    i = 0
    while i < n - 1:
        if deviation(exact, ts[[i, n - 1]], pts[[i, n - 1]]) <= budget:
            keep.append(n - 1)
            break
        lo, hi = i + 1, n - 1  # lo reachable (neighbours always are), hi not
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if deviation(exact, ts[[i, mid]], pts[[i, mid]]) <= budget:
                lo = mid
            else:
                hi = mid
        keep.append(lo)
        i = lo
    return np.asarray(keep)


def _arc_piece(pts: Array, radius: float, budget: float, closed: bool = False) -> Piece:
    pts = _dedupe(pts)
    beta = np.unwrap(np.arctan2(pts[:, 0], pts[:, 1]))  # clockwise from +Y

    def circle(b: Array) -> Array:
        b = np.asarray(b, float)
        return np.stack([radius * np.sin(b), radius * np.cos(b)], axis=-1)

    if closed and len(pts) > 1 and np.allclose(pts[0], pts[-1]):
        beta[-1] = beta[0] + 2 * math.pi * np.sign(beta[-2] - beta[0] or 1)
    step = 2 * math.acos(max(1 - budget / radius, -1.0)) if radius > 0 else math.pi
    keep = [0]
    for k in range(1, len(beta)):
        if abs(beta[k] - beta[keep[-1]]) > step and k - 1 > keep[-1]:
            keep.append(k - 1)
    if keep[-1] != len(beta) - 1:
        keep.append(len(beta) - 1)
    idx = np.asarray(keep)
    return Piece("arc", circle, beta[idx], radius=radius, fixed=pts[idx])


# ------------------------------------------------------------------------------ the command
def run_eval(args: argparse.Namespace) -> int:
    from .cli import EXIT_CHECK_FAILED, number, write_options
    from .output import check_paths, write_all
    from .report import drawing_render
    from .writers import DRAWING_FORMATS

    t0 = time.perf_counter()
    path = args.workbook
    paths = check_paths(args.output, list(DRAWING_FORMATS)) if args.output else []
    tol_in = number("--tolerance", getattr(args, "tolerance", None), "a length in inches")
    tolerance = 0.001 if tol_in is None else tol_in
    if not Path(path).suffix.lower() == ".xlsx":
        raise GearsheetError(path, "the file", "an .xlsx workbook", reason="not an .xlsx name")
    tty = sys.stderr.isatty() and not args.quiet
    book = read_book(path)
    layout = load_layout()
    lay, plan = locate(book, layout)
    if args.engine == "model":
        grids = model_grids(book, progress=tty)
        how = "formulas' ExcelModel (cell by cell)"
        counts = ""
    else:
        def progress(done: int, total: int) -> None:
            if tty:
                print(f"\rrecalculating: {100 * done // max(total, 1):3d}% of {total} formula "
                      "cells", end="", file=sys.stderr, flush=True)

        ev = evaluate(book, progress=progress)
        if tty:
            print("", file=sys.stderr)
        grids = ev.grids
        how = "formulas' parser and functions, one compiled formula per group of cells"
        counts = (f"{len(book.groups)} distinct formulas; {ev.fast_cells} cells by numpy plans "
                  f"of formulas' expression graphs (checked against formulas on samples), "
                  f"{ev.formulas_cells} by formulas' functions")
        if ev.disagreements:
            counts += f"; plan disagreements: {ev.disagreements[:3]}"
    vals = Sheetful(grids)
    params = read_inputs(vals, lay, plan.nmax, tolerance)
    params = replace(params, tolerance=tolerance)
    g = build(params)
    rep = compare(vals, book, g, lay, plan)
    _check_cached(book, vals, rep)
    second = _check_pair(book, vals, g, lay, plan, tolerance, rep)
    t_eval = time.perf_counter() - t0
    drawing = None
    if rep.ok or args.force:
        drawing = assemble(vals, g, lay, plan)
        if second is not None:
            from .pair import Pair
            from .pair_report import side_by_side

            g2, lay2, plan2 = second
            drawing = side_by_side(Pair(g, g2), drawing, assemble(vals, g2, lay2, plan2),
                                   plate=False)
    lines = [
        f"gearsheet eval: {path}: Nmax {plan.nmax}, {lay.rows} rows; {g.N} teeth, "
        f"P {g.P:g}/in, {params.pressure_angle:g} deg, shaft {params.shaft:g} in"
        + (f"; pair with {second[0].N} teeth (sheets {second[1].sheet}, Pair, Mesh)"
           if second is not None else ""),
        f"  recalculated with {how}",
    ]
    if counts:
        lines.append(f"  {counts}")
    lines.append(f"  {'column':<22}{'cells':>8}  {'max |cell - numpy|':>19}  {'tolerance':>9}")
    for c in rep.columns:
        worst = "inf" if math.isinf(c.worst) else f"{c.worst:.2e}"
        lines.append(f"  {c.name:<22}{c.cells:>8}  {worst:>19}  {c.tolerance:>9.0e}  "
                     f"{'ok' if c.ok else 'FAIL'}")
        if not c.ok:
            lines.append(f"      first: {c.first_bad}")
    if rep.formula_problems:
        lines.append(f"  formulas: {len(rep.formula_problems)} cells differ from the layout:")
        lines += [f"      {p}" for p in rep.formula_problems]
    else:
        lines.append(f"  formulas: all {rep.formula_cells} are the layout's")
    if rep.cached_compared:
        if rep.cached_problems:
            lines.append(f"  cached values: {len(rep.cached_problems)} of {rep.cached_compared} "
                         "disagree with the recalculation (the file was saved without a full "
                         "recalculation?):")
            lines += [f"      {p}" for p in rep.cached_problems]
        else:
            lines.append(f"  cached values: all {rep.cached_compared} agree with the "
                         "recalculation")
    else:
        lines.append("  cached values: none in the file")
    lines.append(f"  evaluated in {t_eval:.2f} s")
    if drawing is not None:
        dev = drawing_deviation(drawing)
        lines.append(f"  cut path from the cells: {drawing.vertex_count} vertices, deviation "
                     f"{dev:.6f} in from the true profile (tolerance {tolerance:g} in)")
        if dev > tolerance:
            rep.columns.append(ColumnResult("cut path", drawing.vertex_count, dev, tolerance,
                                            "the workbook's rows are too coarse for this "
                                            "tolerance"))
            lines[-1] += "  FAIL: the workbook's rows are too coarse for this tolerance"
    verdict = "PASS" if rep.ok else ("FAIL (files written anyway: --force)" if args.force
                                      else "FAIL: no cut file written")
    lines.append(f"result: {verdict}")
    if not args.quiet or not rep.ok:
        print("\n".join(lines))
    if (rep.ok or args.force) and paths:
        assert drawing is not None
        opts = write_options(args, params)
        write_all([(p, drawing_render(drawing, p.suffix.lower(), opts)) for p in paths])
        for p in paths:
            print(f"wrote {p}")
    return 0 if rep.ok else EXIT_CHECK_FAILED


def _check_pair(book: Book, vals: Sheetful, g1: Gear, lay1: Layout, plan1: SheetPlan,
                tolerance: float, rep: Report) -> tuple[Gear, Layout, SheetPlan] | None:
    """A pair workbook: gear 2's sheet checked like the Gear sheet (its inputs are formulas of
    the Gear and Pair sheets), and the Mesh sheet's placed outlines against the pair model."""
    from .pair import Pair
    from .pair_layout import gear2_layout, load_pair_layout

    pl = load_pair_layout()
    if pl.sheet not in book.sheets:
        return None
    lay2, plan2 = locate(book, gear2_layout())
    p2 = replace(read_inputs(vals, lay2, plan2.nmax, tolerance), tolerance=tolerance)
    g2 = build(p2)
    rep2 = compare(vals, book, g2, lay2, plan2)
    for c in rep2.columns:
        c.name = f"{lay2.sheet}: {c.name}"
    rep.columns.extend(rep2.columns)
    rep.formula_problems.extend(rep2.formula_problems)
    rep.formula_cells += rep2.formula_cells
    tc, tr = split_addr(pl.cell_of("theta"))
    theta = vals.value(pl.sheet, tr, tc)
    if not isinstance(theta, float):
        raise GearsheetError(f"{pl.sheet}!{pl.cell_of('theta')} (Driver Turn)", theta,
                             "a number of degrees")
    pair = Pair(g1, g2)
    turn1, turn2 = pair.turns(math.radians(theta))
    half = pair.C / 2
    o1 = outline_columns(g1, lay1, plan1.nmax)
    o2 = outline_columns(g2, lay2, plan2.nmax)
    b1, b2 = base_columns(g1, lay1), base_columns(g2, lay2)
    left, right = np.array([-half, 0.0]), np.array([half, 0.0])
    placed = {
        "g1": rotate(np.stack([o1["o_x"], o1["o_y"]], axis=-1), turn1) + left,
        "g2": rotate(np.stack([o2["o_x"], o2["o_y"]], axis=-1), turn2) + right,
        "h1": rotate(np.stack([b1["HX"], b1["HY"]], axis=-1), turn1) + left,
        "h2": rotate(np.stack([b2["HX"], b2["HY"]], axis=-1), turn2) + right,
    }
    res = ColumnResult(f"{pl.data_sheet}: placed gears", 0, 0.0, ABS_TOL)
    for column in pl.columns:
        want = placed[column.key[:2]][:, 0 if column.key.endswith("x") else 1]
        col = pl.col_of(column.key)
        num, _ = vals.column(pl.data_sheet, col, pl.first_data_row, len(want))
        diff = np.abs(num - want)
        diff = np.where(np.isnan(diff), np.inf, diff)
        res.cells += len(want)
        res.worst = max(res.worst, float(diff.max()))
        bad = ~(diff <= ABS_TOL * np.maximum(1.0, np.abs(want)))
        if bad.any() and not res.first_bad:
            k = int(np.flatnonzero(bad)[0])
            r = pl.first_data_row + k
            res.first_bad = _bad_cell(book, pl.data_sheet, r, col,
                                      vals.value(pl.data_sheet, r, col), float(want[k]))
    rep.columns.append(res)
    return g2, lay2, plan2


def model_grids(book: Book, progress: bool = False) -> dict[str, Grid]:
    """The baseline: formulas' ExcelModel loads and calculates the whole workbook cell by cell.
    Its values are put into the same grids as the engine's, so everything after is shared."""
    import re

    import formulas

    from .engine import classify

    if progress:
        print("loading the workbook into formulas' ExcelModel (slow) ...", file=sys.stderr)
    xl = formulas.ExcelModel().loads(book.path).finish()
    if progress:
        print("calculating ...", file=sys.stderr)
    sol = xl.calculate()
    grids = build_grids(book)
    pat = re.compile(r"^'\[[^\]]+\](.+)'!([A-Z]+)([0-9]+)(?::([A-Z]+)([0-9]+))?$")
    from .layout import col_index

    for key, rng in sol.items():
        m = pat.match(str(key))
        if not m:
            continue
        sheet = m.group(1).upper()
        grid = grids.get(sheet)
        if grid is None:
            continue
        r1, c1 = int(m.group(3)), col_index(m.group(2))
        value = np.asarray(getattr(rng, "value", rng), dtype=object)
        if value.ndim != 2:
            continue
        for dr in range(value.shape[0]):
            for dc in range(value.shape[1]):
                r, c = r1 + dr, c1 + dc
                h, w = grid.gid.shape
                if not (0 < r < h and 0 < c < w) or grid.gid[r, c] < 0:
                    continue
                kind, v = classify(value[dr, dc])
                if kind == TEXT and v == "":
                    grid.kind[r, c] = BLANK_TEXT
                elif kind == NUMBER:
                    grid.kind[r, c] = NUMBER
                    grid.num[r, c] = v
                else:
                    grid.kind[r, c] = kind
                    grid.obj[(r, c)] = v
    return grids
