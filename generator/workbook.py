"""The thesis's workbook as live formulas (Section 3.2, Figures 3-1 and 3-2), errata corrected.

Sheet ``Gear``: the inputs where Figure 3-1 has them, the derived values, and the "Huge Reams of
Calculated Numbers": one column per thesis column and six per tooth for n = 0 ... Nmax-1, all
formulas of the inputs (no number computed here is baked in, except the row and tooth indices).
Sheet ``Chart``: an XY scatter of the gear.  Sheet ``Outline``: the chart's data, the teeth
assembled in cutting order, so one series draws any number of teeth (Excel allows 255 series;
one per curve per tooth, the thesis's way, stops at 42 teeth).

Written with openpyxl's write-only mode (rows streamed in order) and then re-packed with fixed
zip timestamps and document dates, so the same gear always gives the same bytes.
"""

from __future__ import annotations

import io
import re
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import replace
from typing import Any, BinaryIO

from openpyxl import Workbook
from openpyxl.cell import WriteOnlyCell
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.chart.layout import Layout as ChartLayout
from openpyxl.chart.layout import ManualLayout
from openpyxl.chart.shapes import GraphicalProperties
from openpyxl.drawing.line import LineProperties
from openpyxl.formatting.rule import FormulaRule
from openpyxl.styles import Alignment, Border, Font, PatternFill, Protection, Side
from openpyxl.worksheet.datavalidation import DataValidation

from .errors import GearsheetError
from .geometry import build
from .layout import (
    Column,
    Derived,
    Input,
    Layout,
    SheetPlan,
    abs_addr,
    col_letter,
    load_layout,
    outline_index,
    outline_sheet_columns,
    outline_template,
    rel_addr,
    render_scalar,
    split_addr,
    status_formula,
)
from .params import TEETH_MAX, GearParams

_FIXED_DATE = "2002-05-10T00:00:00Z"  # the thesis's date: no generation timestamp in the file
_ZIP_DATE = (2002, 5, 10, 0, 0, 0)

_INPUT_FILL = PatternFill("solid", fgColor="FFF2CC")
_INPUT_BORDER = Border(*(Side(style="medium", color="BF9000"),) * 4)
_BOLD = Font(bold=True)
_TITLE = Font(bold=True, size=12)


def check_max_teeth(params: GearParams, max_teeth: float | None) -> int:
    """Tooth column sets to generate: 30 (the thesis's limit), or the gear's own count if it is
    larger; a given --max-teeth must hold the gear."""
    n = int(params.teeth)
    layout = load_layout()
    if max_teeth is None:
        return max(layout.nmax_default, n)
    if max_teeth != int(max_teeth) or not n <= max_teeth <= TEETH_MAX:
        raise GearsheetError(
            "--max-teeth", max_teeth, f"a whole number from {n} (the gear's teeth) to {TEETH_MAX}"
        )
    return int(max_teeth)


def _cell(ws: Any, value: Any, **style: Any) -> WriteOnlyCell:
    c = WriteOnlyCell(ws, value=value)
    for k, v in style.items():
        setattr(c, k, v)
    return c


def _top_rows(ws: Any, lay: Layout, plan: SheetPlan, params: GearParams,
              inputs: dict[str, str] | None = None) -> dict[int, dict[int, Any]]:
    """Cells above the calculated block, as {row: {column: cell}}."""
    cells: dict[int, dict[int, Any]] = {}

    def put(addr: str, value: Any, **style: Any) -> None:
        col, row = split_addr(addr)
        cells.setdefault(row, {})[col] = _cell(ws, value, **style)

    put("A1", "Inputs", font=_TITLE)
    put("E1", "More Inputs", font=_TITLE)
    values = {
        "phi_deg": params.pressure_angle,
        "P": params.diametral_pitch,
        "N": int(params.teeth),
        "s": params.shaft,
        "b_in": params.backlash,
        "K": params.kerf,
    }
    _put_inputs(put, lay.inputs, values if inputs is None else inputs, typed=inputs is None)
    st = lay.status
    put(st["nmax_label_cell"], "Tooth Columns (Nmax)", font=_BOLD)
    put(st["nmax_cell"], plan.nmax)
    put(rel_addr(split_addr(st["nmax_cell"])[0] + 1, split_addr(st["nmax_cell"])[1]),
        "set when the file was generated")
    put(st["command_cell"], "More teeth: gearsheet gear --teeth N ... --max-teeth N -o gear.xlsx")
    put(st["label_cell"], "Status", font=_BOLD)
    put(st["cell"], status_formula(lay, plan.nmax), font=_BOLD)
    _put_derived(put, lay.derived, lambda f: render_scalar(lay, f))
    fr = lay.frame
    put(fr["label_cell"], "Chart frame (invisible series, equal axes)")
    for addr, f in zip(fr["x_cells"] + fr["y_cells"], fr["x_formulas"] + fr["y_formulas"],
                       strict=True):
        put(addr, render_scalar(lay, f))
    put(f"A{lay.title_row}", "Huge Reams of Calculated Numbers", font=_TITLE)
    tooth_row = cells.setdefault(lay.tooth_row, {})
    tooth_row[plan.first_tooth_col - 1] = _cell(ws, "tooth n:", font=_BOLD)
    for n in range(plan.nmax):
        tooth_row[plan.first_tooth_col + 6 * n] = _cell(ws, n, font=_BOLD)
        for k in range(1, 6):
            tooth_row[plan.first_tooth_col + 6 * n + k] = _cell(ws, n)
    return cells


Put = Callable[..., None]


def _put_inputs(put: Put, inputs: tuple[Input, ...], values: dict[str, Any], typed: bool) -> None:
    """Label two columns left of each input, symbol one left, unit one right.  ``typed``: the
    values are what the user types (styled as inputs, unlocked); else formulas that follow
    other sheets, locked like any derived cell."""
    for inp in inputs:
        col, row = split_addr(inp.cell)
        put(rel_addr(col - 2, row), inp.label, font=_BOLD)
        put(rel_addr(col - 1, row), inp.symbol)
        if typed:
            put(inp.cell, values[inp.key], fill=_INPUT_FILL, border=_INPUT_BORDER,
                protection=Protection(locked=False), font=_BOLD)
        else:
            put(inp.cell, values[inp.key], font=_BOLD)
        put(rel_addr(col + 1, row), inp.unit)


def _put_derived(put: Put, derived: tuple[Derived, ...], render: Callable[[str], str]) -> None:
    """Each section's heading on the row above its first cell; label, symbol, formula, note."""
    for i, d in enumerate(derived):
        if d.section and (i == 0 or d.section != derived[i - 1].section):
            put(f"A{d.row - 1}", d.section, font=_TITLE)
        put(f"A{d.row}", d.label)
        put(f"B{d.row}", d.symbol)
        put(d.cell, render(d.formula), number_format="0.000000000")
        put(f"D{d.row}", d.note)


def _data_cells(lay: Layout, plan: SheetPlan) -> Iterator[list[Any]]:
    """The header row and the rows of the calculated block on the Gear sheet."""
    tooth_n = {}
    templates: list[tuple[int, Column, str, list[str], int]] = []
    for column in lay.columns:
        c = plan.col[column.key]
        templates.append((c, column, plan.template(column.formula, c) if column.formula else "",
                          [plan.template(f, c) for f in column.first], plan.length(column)))
    for n in range(plan.nmax):
        for tc in lay.tooth_columns:
            c = plan.col[f"{tc.key}{n}"]
            tooth_n[c] = n
            templates.append((c, tc, plan.template(tc.formula, c), [], lay.rows))
    width = plan.first_tooth_col - 1 + 6 * plan.nmax
    header: list[Any] = [None] * width
    for c, column, *_ in templates:
        header[c - 1] = column.header.format(n=tooth_n.get(c, ""))
    yield header
    height = max(t[4] for t in templates)
    for i in range(height):
        r = plan.r0 + i
        row: list[Any] = [None] * width
        for c, column, tmpl, first, length in templates:
            if i >= length:
                continue
            if column.constant:
                row[c - 1] = int(column.constant.format(i=i))
            elif i < len(first):
                row[c - 1] = first[i].format(r=r, q=r - 1)
            else:
                row[c - 1] = tmpl.format(r=r, q=r - 1)
        yield row


def _outline_rows(lay: Layout, plan: SheetPlan) -> Iterator[list[Any]]:
    """The outline sheet: the outline columns, a blank column, the profile columns."""
    ocols, pcols = lay.outline_columns, lay.profile_columns
    otmpl = {c.key: outline_template(lay, plan, c.formula) for c in ocols if c.formula}
    ptmpl = {c.key: outline_template(lay, plan, c.formula) for c in pcols if c.formula}
    yield [c.header for c in ocols] + [None] + [c.header for c in pcols]
    for i in range(max(plan.outline_length, plan.profile_length)):
        r = 2 + i
        row: list[Any] = []
        if i < plan.outline_length:
            n, j = outline_index(lay.rows, i)
            for c in ocols:
                row.append(int(c.constant.format(n=n, j=j)) if c.constant
                           else otmpl[c.key].format(r=r, q=r - 1))
        else:
            row += [None] * len(ocols)
        row.append(None)
        if i < plan.profile_length:
            for c in pcols:
                row.append(int(c.constant.format(k=i)) if c.constant
                           else ptmpl[c.key].format(r=r, q=r - 1))
        yield row


Rule = tuple[str, str, str, str | None, str]  # type, operator, formula1, formula2, error


def _validations(ws: Any, lay: Layout, nmax: int) -> None:
    root = abs_addr(lay.cell_of("D_R"))
    rules: dict[str, Rule] = {
        "phi_deg": ("decimal", "between", "10", "35",
                    "Pressure Angle must be between 10 and 35 degrees."),
        "P": ("decimal", "greaterThan", "0", None, "Diametral Pitch must be a positive number."),
        "N": ("whole", "between", "3", str(nmax),
              f"Number of Teeth must be a whole number from 3 to {nmax} in this file. For more "
              f"teeth regenerate it: gearsheet gear --teeth N ... --max-teeth N -o gear.xlsx"),
        "s": ("decimal", "between", "0", root,
              "Shaft Diameter must be 0 (no hole) or more, and less than the Root Diameter."),
        "b_in": ("decimal", "greaterThanOrEqual", "0", None,
                 "Backlash must be 0 or more inches (leave it empty for Eq. 3-8)."),
        "K": ("decimal", "greaterThanOrEqual", "0", None, "Kerf must be 0 or more inches."),
    }
    _add_validations(ws, lay.inputs, rules, blank_ok={"b_in"})


def _add_validations(ws: Any, inputs: tuple[Input, ...], rules: dict[str, Rule],
                     blank_ok: set[str]) -> None:
    """Data validation with an input message and a stop-style error message per input cell."""
    by_key = {i.key: i for i in inputs}
    for key, (kind, op, f1, f2, error) in rules.items():
        inp = by_key[key]
        dv = DataValidation(type=kind, operator=op, formula1=f1, formula2=f2,
                            allow_blank=(key in blank_ok), showErrorMessage=True,
                            showInputMessage=True, errorStyle="stop",
                            errorTitle=f"{inp.label}", error=error,
                            promptTitle=f"{inp.label} {inp.symbol}", prompt=inp.prompt[:255])
        dv.add(inp.cell)
        ws.data_validations.append(dv)


def _series(ws: Any, xcol: int, ycol: int, r1: int, r2: int, name: str,
            visible: bool = True, width: int = 9525, colour: str = "000000") -> Series:
    s = Series(Reference(ws, min_col=ycol, min_row=r1, max_row=r2),
               Reference(ws, min_col=xcol, min_row=r1, max_row=r2), title=name)
    s.marker.symbol = "none"
    s.smooth = False
    line = LineProperties(solidFill=colour, w=width) if visible else LineProperties(noFill=True)
    s.graphicalProperties = GraphicalProperties(ln=line)
    return s


def _cells_series(ws: Any, block: dict[str, Any], name: str, visible: bool,
                  colour: str = "000000") -> Series:
    (xc, xr0), (_, xr1) = split_addr(block["x_cells"][0]), split_addr(block["x_cells"][1])
    (yc, yr0), (_, yr1) = split_addr(block["y_cells"][0]), split_addr(block["y_cells"][1])
    assert (xr0, xr1) == (yr0, yr1)
    return _series(ws, xc, yc, xr0, xr1, name, visible, colour=colour)


def _scatter(series: list[Series], size_cm: float = 15) -> ScatterChart:
    """Thin lines, no markers, no legend, square chart with a square inner plot area: with an
    invisible square frame series both axes see the same data range on the same length, so
    they scale alike and a round gear looks round, whatever the inputs."""
    chart = ScatterChart(scatterStyle="line")
    chart.style = 1
    chart.series.extend(series)
    chart.legend = None
    # No chart title: LibreOffice shows a cell-linked title as "Chart Title"; the live title sits
    # in the cell above the chart instead.
    for axis, name in ((chart.x_axis, "x (in)"), (chart.y_axis, "y (in)")):
        axis.delete = False
        axis.title = name
        axis.majorGridlines = None
        axis.crosses = "min"
    chart.width = size_cm
    chart.height = size_cm
    # chart.layout, not chart.plot_area.layout: openpyxl writes the former into the plot area
    # and overwrites the latter with it (None), which left LibreOffice to size the plot area by
    # its tick labels (x 2.9 % shorter than y for the 12-tooth default gear).
    chart.layout = ChartLayout(manualLayout=ManualLayout(
        layoutTarget="inner", xMode="edge", yMode="edge", x=0.13, y=0.1, w=0.8, h=0.8))
    return chart


def _gear_chart(lay: Layout, plan: SheetPlan, outline_ws: Any, gear_ws: Any) -> ScatterChart:
    last = 1 + plan.outline_length
    oc = outline_sheet_columns(lay)
    return _scatter([
        _series(outline_ws, oc["o_x"], oc["o_y"], 2, last, "gear"),
        _series(gear_ws, plan.col["HX"], plan.col["HY"], plan.r0, plan.r0 + 360, "shaft hole"),
        _cells_series(gear_ws, lay.frame, "frame", visible=False),
    ])


def _write_gear(wb: Any, lay: Layout, plan: SheetPlan, params: GearParams,
                inputs: dict[str, str] | None = None, chart: bool = True) -> tuple[Any, Any]:
    """A gear sheet, its outline sheet and (for the Gear sheet) its chart sheet.  ``inputs``
    replaces the input values by formulas (gear 2 of a pair follows the Gear and Pair sheets)."""
    ws = wb.create_sheet(lay.sheet)
    chart_ws = wb.create_sheet(lay.chart_sheet) if chart else None
    outline_ws = wb.create_sheet(lay.outline_sheet)
    for c, width in ((1, 26), (2, 10), (3, 16), (4, 44), (5, 22), (6, 8), (7, 12), (8, 36)):
        ws.column_dimensions[col_letter(c)].width = width
    ws.freeze_panes = f"B{lay.first_data_row}"
    for sheet in (ws, outline_ws, chart_ws):
        if sheet is not None:
            sheet.protection.sheet = True
    if inputs is None:
        _validations(ws, lay, plan.nmax)
    status = lay.status["cell"]
    ws.conditional_formatting.add(
        status,
        FormulaRule(formula=[f'{status}<>"OK"'], fill=PatternFill("solid", fgColor="F4CCCC"),
                    font=Font(bold=True, color="9C0006")))
    top = _top_rows(ws, lay, plan, params, inputs)
    _append_rows(ws, top, lay.header_row - 1)
    data = _data_cells(lay, plan)
    header = next(data)
    ws.append([_cell(ws, h, font=_BOLD, alignment=Alignment(horizontal="center"))
               if h is not None else None for h in header])
    for row in data:
        ws.append(row)
    for orow in _outline_rows(lay, plan):
        outline_ws.append(orow)
    if chart_ws is not None:
        chart_ws.append([_cell(chart_ws, f"='{lay.sheet}'!{abs_addr(lay.cell_of('title'))}",
                               font=Font(bold=True, size=14))])
        chart_ws.add_chart(_gear_chart(lay, plan, outline_ws, ws), "A3")
    return ws, outline_ws


def _append_rows(ws: Any, cells: dict[int, dict[int, Any]], last_row: int) -> None:
    for r in range(1, last_row + 1):
        row_cells = cells.get(r, {})
        if not row_cells:
            ws.append([])
            continue
        row: list[Any] = [None] * max(row_cells)
        for c, cell in row_cells.items():
            row[c - 1] = cell
        ws.append(row)


def _write_pair(wb: Any, plans: dict[str, SheetPlan], p2: GearParams) -> Any:
    """The Pair sheet: gear 2's inputs, the pair's derived values, both gears placed in mesh and
    a chart of them; typing a driver turn in the turn cell steps through the mesh."""
    from .pair_layout import load_pair_layout, pair_status_formula, pair_template

    pl = load_pair_layout()
    gear, gear2 = plans["gear"], plans["gear2"]
    ws = wb.create_sheet(pl.sheet, 1)
    ws.protection.sheet = True
    for c, width in ((1, 34), (2, 14), (3, 16), (4, 40)):
        ws.column_dimensions[col_letter(c)].width = width
    cells: dict[int, dict[int, Any]] = {}

    def put(addr: str, value: Any, **style: Any) -> None:
        col, row = split_addr(addr)
        cells.setdefault(row, {})[col] = _cell(ws, value, **style)

    put("A1", "Pair of Gears: gear 1 is the Gear sheet's gear", font=_TITLE)
    put("A2", "Inputs", font=_TITLE)
    _put_inputs(put, pl.inputs, {"N2": int(p2.teeth), "s2": p2.shaft, "theta": 0.0},
                typed=True)
    put(pl.status["label_cell"], "Status", font=_BOLD)
    put(pl.status["cell"], pair_status_formula(pl, gear.layout, gear2.nmax), font=_BOLD)
    put("A7", "The chart shows the cut paths: with a kerf K each runs K/2 outside its part, so "
              "there they come K closer than the parts will.")
    root2 = f"'{gear2.layout.sheet}'!{abs_addr(gear2.layout.cell_of('D_R'))}"
    _add_validations(ws, pl.inputs, {
        "N2": ("whole", "between", "3", str(gear2.nmax),
               f"Teeth of Gear 2 must be a whole number from 3 to {gear2.nmax} in this file; "
               "for more, regenerate it with gearsheet pair ... --max-teeth N2."),
        "s2": ("decimal", "between", "0", root2,
               "Shaft Diameter of Gear 2 must be 0 (no hole) or more, and less than gear 2's "
               "root diameter."),
        "theta": ("decimal", "between", "-36000", "36000",
                  "Driver Turn is an angle in degrees."),
    }, blank_ok=set())
    put(pl.chart_anchor.rstrip("0123456789") + "1", "=" + abs_addr(pl.cell_of("title")),
        font=Font(bold=True, size=14))
    _put_derived(put, pl.derived, lambda f: pair_template(f, plans, pl))
    for block, label in ((pl.frame, "Chart frame (invisible, equal axes)"),
                         (pl.centres, "Line of centres")):
        put(block["label_cell"], label)
        for addr, f in zip(block["x_cells"] + block["y_cells"],
                           block["x_formulas"] + block["y_formulas"], strict=True):
            put(addr, pair_template(f, plans, pl), number_format="0.0000")
    _append_rows(ws, cells, max(cells))
    data_ws = wb.create_sheet(pl.data_sheet)
    data_ws.protection.sheet = True
    r0 = pl.first_data_row
    lengths = {"outline": gear.outline_length, "outline2": gear2.outline_length, "hole": 361}
    data_ws.append([_cell(data_ws, c.header, font=_BOLD) for c in pl.columns])
    templates = [(pair_template(c.formula, plans, pl), lengths[c.rows]) for c in pl.columns]
    offset = gear.r0 - r0  # the gear sheets' data row of this sheet's row r
    for r in range(r0, r0 + max(n for _, n in templates)):
        data_ws.append([tmpl.format(r=r, h=r + offset) if r < r0 + n else None
                        for tmpl, n in templates])
    last1 = r0 + gear.outline_length - 1
    last2 = r0 + gear2.outline_length - 1
    cx = pl.col_of
    pair_chart = _scatter([
        _series(data_ws, cx("g1x"), cx("g1y"), r0, last1, "gear 1"),
        _series(data_ws, cx("g2x"), cx("g2y"), r0, last2, "gear 2"),
        _series(data_ws, cx("h1x"), cx("h1y"), r0, r0 + 360, "hole 1"),
        _series(data_ws, cx("h2x"), cx("h2y"), r0, r0 + 360, "hole 2"),
        _cells_series(ws, pl.centres, "line of centres", visible=True, colour="FF7F0E"),
        _cells_series(ws, pl.frame, "frame", visible=False),
    ], size_cm=16)
    ws.add_chart(pair_chart, pl.chart_anchor)
    return ws


def write_workbook(stream: BinaryIO, *, params: GearParams, max_teeth: int,
                   pair_with: GearParams | None = None, rows: int | None = None) -> None:
    """Write the workbook for ``params`` with ``max_teeth`` tooth column sets to ``stream``;
    with ``pair_with``, also the Pair sheet and gear 2's sheets.  ``rows`` overrides the
    layout's rows per curve column (small test workbooks)."""
    build(params)  # refuse a gear the CLI would refuse, before writing anything
    lay = load_layout() if rows is None else replace(load_layout(), rows=rows)
    plan = lay.sheet_for(max_teeth)
    wb = Workbook(write_only=True)
    _write_gear(wb, lay, plan, params)
    if pair_with is not None:
        from .pair_layout import gear2_layout, input_formulas

        build(pair_with)
        lay2 = gear2_layout(lay.rows)
        plan2 = lay2.sheet_for(max(max_teeth, int(pair_with.teeth)))
        _write_gear(wb, lay2, plan2, pair_with, input_formulas(lay, lay2), chart=False)
        _write_pair(wb, {"gear": plan, "gear2": plan2}, pair_with)
    raw = io.BytesIO()
    wb.save(raw)
    stream.write(_deterministic(raw.getvalue()))


def _deterministic(data: bytes) -> bytes:
    """Same zip, with fixed member timestamps and fixed document dates."""
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(data)) as src, \
            zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            body = src.read(info.filename)
            if info.filename == "docProps/core.xml":
                body = re.sub(rb"(<dcterms:(created|modified)[^>]*>)[^<]*(</dcterms:)",
                              rb"\g<1>" + _FIXED_DATE.encode() + rb"\g<3>", body)
            member = zipfile.ZipInfo(info.filename, date_time=_ZIP_DATE)
            member.compress_type = zipfile.ZIP_DEFLATED
            member.external_attr = 0o644 << 16
            dst.writestr(member, body)
    return out.getvalue()
