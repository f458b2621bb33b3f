"""UNO side of the LibreOffice driver: run by the system /usr/bin/python3, never imported.

python3-uno exists only for Debian's system Python, so generator/libreoffice.py (in the venv) runs
this script as a child process and talks to it in JSON lines: one request per line on stdin, one
answer per line on stdout.  The script connects to an soffice that the driver has already started
with ``--accept=pipe,name=PIPE;urp;`` and keeps the documents it opened until told to close them,
so a test can open a workbook once and set/recalculate/read it many times.

    usage: lo_uno_client.py PIPE CONNECT_TIMEOUT_SECONDS SOFFICE_PGID PROFILE_DIR

The first line it writes says whether the connection was made.  If stdin ends without a
"quit" (the driver was killed), the script stops soffice's process group and removes the profile:
soffice runs in a session of its own, so nothing else would.  Every answer is
``{"ok": true, "result": ...}`` or ``{"ok": false, "error": {"kind": ..., "message": ...}}``;
``kind`` is ``bad_input`` (a sheet, cell or path the caller named is wrong; then ``field``,
``value`` and ``allowed`` say which) or ``failed`` (LibreOffice could not do it).  Tracebacks go
to stderr, which the driver keeps in a log file.

Only the standard library and uno are used.  Lengths inside LibreOffice are 1/100 mm.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import traceback
from typing import Any

import uno  # type: ignore[import-not-found]
from com.sun.star.beans import PropertyValue  # type: ignore[import-not-found]
from com.sun.star.connection import NoConnectException  # type: ignore[import-not-found]

# com.sun.star.sheet.AddressConvention.XL_A1: formulas in Excel's own notation (commas between
# arguments, Sheet!A1), the notation openpyxl stores and a user types into Excel.
XL_A1 = 1
# com.sun.star.sheet.FormulaLanguage.XL_ENGLISH and FormulaMapGroup.ALL_EXCEPT_SPECIAL: Excel's
# English function names and separators (the locale's own map may use ";" or German names).
XL_ENGLISH = 4
ALL_GROUPS_EXCEPT_SPECIAL = 0x7FFFFFFF
# com.sun.star.document.MacroExecMode.NEVER_EXECUTE / UpdateDocMode.NO_UPDATE: a workbook is
# data, never code, and never pulls in external links.
NEVER_EXECUTE = 0
NO_UPDATE = 0
# com.sun.star.sheet.CellFlags: everything a cell can hold.
ALL_CONTENT = 1 | 2 | 4 | 8 | 16 | 32 | 64 | 128 | 256 | 512
# VALUE | DATETIME | STRING | FORMULA: what Calc's Delete key removes.  Clearing HARDATTR too
# would drop the cell's data validation (and formats) along with its value.
TYPED_CONTENT = 1 | 2 | 4 | 16
FILTERS = {"xlsx": "Calc MS Excel 2007 XML", "ods": "calc8", "pdf": "calc_pdf_Export"}
# A page one metre square (1/100 mm) on which Calc lays out the sheet to be measured.
MEASURING_PAGE = 100000


class BadInputError(Exception):
    def __init__(self, field: str, value: object, allowed: str, reason: str = "") -> None:
        self.field, self.value, self.allowed, self.reason = field, value, allowed, reason
        super().__init__(f"{field}: {value!r} is not allowed; allowed: {allowed}")


class OfficeError(Exception):
    pass


def prop(name: str, value: Any) -> Any:
    p = PropertyValue()
    p.Name = name
    p.Value = value
    return p


def props(**kw: Any) -> tuple[Any, ...]:
    return tuple(prop(k, v) for k, v in kw.items())


def filter_data(**kw: Any) -> Any:
    return uno.Any("[]com.sun.star.beans.PropertyValue", props(**kw))


def connect(pipe: str, timeout: float) -> tuple[Any, Any]:
    local = uno.getComponentContext()
    resolver = local.ServiceManager.createInstanceWithContext(
        "com.sun.star.bridge.UnoUrlResolver", local)
    url = f"uno:pipe,name={pipe};urp;StarOffice.ComponentContext"
    deadline = time.monotonic() + timeout
    while True:
        try:
            ctx = resolver.resolve(url)
            break
        except NoConnectException:
            if time.monotonic() > deadline:
                raise OfficeError(
                    f"no UNO connection on pipe {pipe} within {timeout:g} s") from None
            time.sleep(0.05)
    desktop = ctx.ServiceManager.createInstanceWithContext("com.sun.star.frame.Desktop", ctx)
    return ctx, desktop


class Session:
    def __init__(self, ctx: Any, desktop: Any) -> None:
        self.ctx = ctx
        self.desktop = desktop
        self.docs: dict[int, Any] = {}
        self.next_id = 1

    # -- documents -------------------------------------------------------------------------

    def doc(self, args: dict[str, Any]) -> Any:
        try:
            return self.docs[int(args["doc"])]
        except (KeyError, ValueError):
            raise BadInputError("doc", args.get("doc"), "a document this session opened") from None

    def op_open(self, args: dict[str, Any]) -> dict[str, Any]:
        path = os.path.abspath(args["path"])
        if not os.path.isfile(path):
            raise BadInputError("workbook", args["path"], "an existing workbook file",
                           reason="no such file")
        url = uno.systemPathToFileUrl(path)
        doc = self.desktop.loadComponentFromURL(
            url, "_blank", 0,
            props(Hidden=True, MacroExecutionMode=NEVER_EXECUTE, UpdateDocMode=NO_UPDATE))
        if doc is None or not doc.supportsService("com.sun.star.sheet.SpreadsheetDocument"):
            if doc is not None:
                doc.close(True)
            raise BadInputError("workbook", args["path"], "a workbook LibreOffice Calc can open",
                           reason="LibreOffice could not load it")
        doc_id = self.next_id
        self.next_id += 1
        self.docs[doc_id] = doc
        return {"doc": doc_id, "sheets": list(doc.Sheets.ElementNames)}

    def op_close(self, args: dict[str, Any]) -> None:
        doc = self.doc(args)
        del self.docs[int(args["doc"])]
        doc.close(True)

    def sheet(self, doc: Any, name: str) -> Any:
        if not doc.Sheets.hasByName(name):
            raise BadInputError("sheet", name, "one of " + ", ".join(doc.Sheets.ElementNames))
        return doc.Sheets.getByName(name)

    def cell_range(self, doc: Any, sheet_name: str, ref: str) -> Any:
        sheet = self.sheet(doc, sheet_name)
        try:
            return sheet.getCellRangeByName(ref)
        except Exception:
            raise BadInputError(f"{sheet_name}!{ref}", ref, "an A1 cell or range address") from None

    # -- cells -----------------------------------------------------------------------------

    def op_set(self, args: dict[str, Any]) -> None:
        """As a user typing: a number becomes a number, "=..." a formula in Excel's notation,
        any other text stays text, null empties the cell."""
        doc = self.doc(args)
        parser = None
        for sheet_name, ref, value in args["cells"]:
            cell = self.cell_range(doc, sheet_name, ref)
            if cell.getRangeAddress().EndColumn != cell.getRangeAddress().StartColumn or \
                    cell.getRangeAddress().EndRow != cell.getRangeAddress().StartRow:
                raise BadInputError(f"{sheet_name}!{ref}", ref, "a single cell")
            cell = cell.getCellByPosition(0, 0)
            if value is None:
                cell.clearContents(TYPED_CONTENT)
            elif isinstance(value, (int, float)):
                cell.setValue(float(value))
            elif isinstance(value, str) and value.startswith("=") and len(value) > 1:
                if parser is None:
                    parser = excel_parser(doc)
                address = cell.getCellAddress()
                cell.setTokens(parser.parseFormula(value[1:], address))
            elif isinstance(value, str):
                cell.setString(value)
            else:
                raise BadInputError(f"{sheet_name}!{ref}", value, "a number, text or null")

    def op_calculate(self, args: dict[str, Any]) -> float:
        doc = self.doc(args)
        t0 = time.perf_counter()
        doc.calculateAll()
        return time.perf_counter() - t0

    def op_read(self, args: dict[str, Any]) -> list[dict[str, Any]]:
        doc = self.doc(args)
        return [self.read_range(doc, sheet_name, ref, bool(args.get("formulas")))
                for sheet_name, ref in args["ranges"]]

    def read_range(self, doc: Any, sheet_name: str, ref: str, formulas: bool) -> dict[str, Any]:
        rng = self.cell_range(doc, sheet_name, ref)
        box = rng.getRangeAddress()
        # getDataArray is one UNO call for the whole block (one call per cell costs ~60 us over
        # the pipe): numbers come as floats, text as str, both empty cells and "" as "", and
        # error results as None.
        rows = [list(r) for r in rng.getDataArray()]
        errors = [(r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v is None]
        for empty in rng.queryEmptyCells().getRangeAddresses():
            for r in range(empty.StartRow - box.StartRow, empty.EndRow - box.StartRow + 1):
                row = rows[r]
                for c in range(empty.StartColumn - box.StartColumn,
                               empty.EndColumn - box.StartColumn + 1):
                    row[c] = None
        out: dict[str, Any] = {"values": rows, "errors": self.error_texts(doc, rng, errors)}
        if formulas:
            out["formulas"] = self.formulas(doc, rng, len(rows), len(rows[0]) if rows else 0)
        return out

    def error_texts(self, doc: Any, rng: Any, cells: list[tuple[int, int]]) -> list[list[Any]]:
        """[row, col, text] for each error cell, as Calc shows it ("#N/A", "Err:502").

        Tens of thousands of #N/A are normal in the gear workbook (teeth beyond N) and one UNO
        call per cell costs ~60 us, so past a few cells the texts come from the sheet written
        as CSV "as shown" (0.05 s for 80,000 cells; ISNA or ERROR.TYPE over the range took
        0.7 s), which leaves the document untouched."""
        shown = self.sheet_as_shown(doc, rng) if len(cells) > 16 else []
        box = rng.getRangeAddress()
        top, left = box.StartRow, box.StartColumn  # a UNO struct's fields are slow to read
        out = []
        for r, c in cells:
            row, col = top + r, left + c
            text = shown[row][col] if row < len(shown) and col < len(shown[row]) else ""
            if not text.startswith(("#", "Err:")):
                text = rng.getCellByPosition(c, r).getString()
            out.append([r, c, text])
        return out

    def sheet_as_shown(self, doc: Any, rng: Any) -> list[list[str]]:
        """The range's sheet as CSV text, from A1: Calc's "Text CSV" filter with tokens
        separator ",", quote '"', UTF-8, from line 1, ..., save as shown, no formulas, and
        (12th token, 1-based) the one sheet to write, which makes it name the file
        NAME-SHEET.csv."""
        index = rng.getRangeAddress().Sheet + 1
        with tempfile.TemporaryDirectory(prefix="gearsheet-csv-") as tmp:
            url = uno.systemPathToFileUrl(os.path.join(tmp, "sheet.csv"))
            doc.storeToURL(url, props(
                FilterName="Text - txt - csv (StarCalc)", Overwrite=True,
                FilterOptions=f"44,34,76,1,,0,false,true,true,false,false,{index}"))
            written = [n for n in os.listdir(tmp) if n.endswith(".csv")]
            if len(written) != 1:
                return []
            with open(os.path.join(tmp, written[0]), encoding="utf-8", newline="") as f:
                return list(csv.reader(f))

    def formulas(self, doc: Any, rng: Any, n_rows: int, n_cols: int) -> list[list[Any]]:
        """Excel-notation formulas ("=IF(A3>1,A3,NA())") or None for cells without one.  Two
        UNO calls per formula cell: fine for checking a few columns, slow for 80,000 cells."""
        parser = excel_parser(doc)
        out: list[list[Any]] = [[None] * n_cols for _ in range(n_rows)]
        box = rng.getRangeAddress()
        for block in rng.queryContentCells(16).getRangeAddresses():  # CellFlags.FORMULA
            for r in range(block.StartRow - box.StartRow, block.EndRow - box.StartRow + 1):
                for c in range(block.StartColumn - box.StartColumn,
                               block.EndColumn - box.StartColumn + 1):
                    cell = rng.getCellByPosition(c, r)
                    out[r][c] = "=" + parser.printFormula(cell.getTokens(), cell.getCellAddress())
        return out

    def op_protection(self, args: dict[str, Any]) -> list[dict[str, Any]]:
        doc = self.doc(args)
        out = []
        for sheet_name, ref in args["cells"]:
            cell = self.cell_range(doc, sheet_name, ref).getCellByPosition(0, 0)
            protection = cell.CellProtection
            v = cell.Validation
            validation = None
            kind = v.Type.value  # com.sun.star.sheet.ValidationType: ANY, WHOLE, DECIMAL, ...
            if kind != "ANY" or v.ShowInputMessage or v.ShowErrorMessage:
                validation = {
                    "type": kind, "operator": v.Operator.value,
                    "formula1": v.getFormula1(), "formula2": v.getFormula2(),
                    "allow_blank": bool(v.IgnoreBlankCells),
                    "show_input": bool(v.ShowInputMessage), "input_title": v.InputTitle,
                    "input_message": v.InputMessage,
                    "show_error": bool(v.ShowErrorMessage), "error_title": v.ErrorTitle,
                    "error_message": v.ErrorMessage, "error_style": v.ErrorAlertStyle.value,
                }
            out.append({"locked": bool(protection.IsLocked), "hidden": bool(protection.IsHidden),
                        "formula_hidden": bool(protection.IsFormulaHidden),
                        "sheet_protected": bool(self.sheet(doc, sheet_name).isProtected()),
                        "validation": validation})
        return out

    # -- files -----------------------------------------------------------------------------

    def op_save(self, args: dict[str, Any]) -> None:
        """Store a copy (the open document keeps its own file name) in the given format."""
        doc = self.doc(args)
        kind = args["format"]
        if kind not in ("xlsx", "ods"):
            raise BadInputError("format", kind, "xlsx or ods")
        url = uno.systemPathToFileUrl(os.path.abspath(args["path"]))
        doc.storeToURL(url, props(FilterName=FILTERS[kind], Overwrite=True))

    def op_export_pdf(self, args: dict[str, Any]) -> dict[str, Any]:
        """One sheet (a chart sheet) as one PDF page that holds all of it at 100 %.

        Calc prints a sheet's print range (by default A1 to the last used cell, drawing object
        or overflowing text) in whole columns and rows on pages of the sheet's page style (A4
        portrait with 2 cm margins unless the file says otherwise): a chart wider than 17 cm
        spills onto a second page.  So for the export every other sheet is hidden (hidden
        sheets are not exported), the sheet gets a page style one metre square, Calc's own
        pagination reports the size of what it prints (getRenderer: CalcPageContentSize), and
        the page is set to that plus the margin.  The empty column and row in which the charts
        end are first narrowed to end with them, so that the page does not carry up to a column
        of white, unless text then overflows further.  Everything is put back afterwards.
        """
        doc = self.doc(args)
        name = args["sheet"]
        sheet = self.sheet(doc, name)
        margin = round(float(args["margin_mm"]) * 100)
        draw_page = sheet.DrawPage
        shapes = [draw_page.getByIndex(i) for i in range(draw_page.Count)]
        boxes = [s.BoundRect for s in shapes]
        for box in boxes:
            if box.Width <= 1 or box.Height <= 1:
                raise OfficeError(
                    f"the chart on sheet {name!r} has no size ({box.Width} x {box.Height} "
                    "1/100 mm), so LibreOffice draws nothing; openpyxl writes a chartsheet's "
                    "chart with ext 0 x 0: set chart.anchor.ext after add_chart")
        if not shapes and sheet.queryContentCells(ALL_CONTENT).getCount() == 0:
            raise BadInputError("sheet", name, "a sheet with a chart or cells to export",
                                reason="the sheet is empty")
        right = max([b.X + b.Width for b in boxes] + [0])
        bottom = max([b.Y + b.Height for b in boxes] + [0])
        cursor = sheet.createCursor()
        cursor.gotoEndOfUsedArea(False)
        used = cursor.getRangeAddress()
        # a shape that resizes with its cells would shrink with the narrowed column
        fixed = bool(shapes) and not any(
            s.getPropertySetInfo().hasPropertyByName("ResizeWithCell") and s.ResizeWithCell
            for s in shapes)

        styles = doc.StyleFamilies.getByName("PageStyles")
        style_name = "gearsheet export"
        old_style = sheet.PageStyle
        visible = {n: doc.Sheets.getByName(n).IsVisible for n in doc.Sheets.ElementNames}
        narrowed: list[tuple[Any, str, int]] = []
        try:
            sheet.IsVisible = True
            for other in doc.Sheets.ElementNames:
                if other != name:
                    doc.Sheets.getByName(other).IsVisible = False
            if styles.hasByName(style_name):
                styles.removeByName(style_name)
            style = doc.createInstance("com.sun.star.style.PageStyle")
            styles.insertByName(style_name, style)
            style.Width = style.Height = MEASURING_PAGE
            for side in ("LeftMargin", "RightMargin", "TopMargin", "BottomMargin"):
                setattr(style, side, 0)
            for off in ("HeaderIsOn", "FooterIsOn", "CenterHorizontally", "CenterVertically",
                        "PrintGrid", "PrintHeaders", "PrintAnnotations"):
                setattr(style, off, False)
            style.PageScale = 100
            sheet.PageStyle = style_name

            last_col = column_of(sheet, right)
            last_row = row_of(sheet, bottom)
            if fixed and last_col > used.EndColumn:
                start = sheet.getCellByPosition(last_col, 0).Position.X
                narrowed.append(narrow(sheet.Columns.getByIndex(last_col), "Width", right - start))
            if fixed and last_row > used.EndRow:
                start = sheet.getCellByPosition(0, last_row).Position.Y
                narrowed.append(narrow(sheet.Rows.getByIndex(last_row), "Height",
                                       bottom - start))
            printed, size = printed_range(doc)
            # text that overflows past a narrowed column or row gets its width back
            spilled = [n for n in narrowed if (printed.EndColumn > last_col if n[1] == "Width"
                                               else printed.EndRow > last_row)]
            if spilled:
                restore(spilled)
                narrowed = [n for n in narrowed if n not in spilled]
                printed, size = printed_range(doc)

            style.Width = size.Width + 2 * margin
            style.Height = size.Height + 2 * margin
            for side in ("LeftMargin", "RightMargin", "TopMargin", "BottomMargin"):
                setattr(style, side, margin)
            url = uno.systemPathToFileUrl(os.path.abspath(args["path"]))
            doc.storeToURL(url, props(FilterName=FILTERS["pdf"], Overwrite=True,
                                      FilterData=filter_data(ExportNotes=False)))
        finally:
            for other, was_visible in visible.items():
                if other != name:
                    doc.Sheets.getByName(other).IsVisible = was_visible
            sheet.IsVisible = visible[name]
            sheet.PageStyle = old_style
            if styles.hasByName(style_name):
                styles.removeByName(style_name)
            restore(narrowed)
        return {"page_mm": [(size.Width + 2 * margin) / 100, (size.Height + 2 * margin) / 100],
                "margin_mm": margin / 100,
                "shapes_mm": [[(b.X + margin) / 100, (b.Y + margin) / 100, b.Width / 100,
                               b.Height / 100] for b in boxes]}

    def op_version(self, args: dict[str, Any]) -> str:
        provider = self.ctx.ServiceManager.createInstanceWithContext(
            "com.sun.star.configuration.ConfigurationProvider", self.ctx)
        access = provider.createInstanceWithArguments(
            "com.sun.star.configuration.ConfigurationAccess",
            (prop("nodepath", "/org.openoffice.Setup/Product"),))
        return f"{access.ooName} {access.ooSetupVersionAboutBox}"

    def quit(self) -> None:
        for doc in self.docs.values():
            with contextlib.suppress(Exception):
                doc.close(True)
        self.docs.clear()
        # the bridge drops while soffice exits; the driver waits for the process
        with contextlib.suppress(Exception):
            self.desktop.terminate()


def excel_parser(doc: Any) -> Any:
    """A FormulaParser for Excel's notation whatever the office's locale: English function
    names, commas between arguments, Sheet!A1 references."""
    parser = doc.createInstance("com.sun.star.sheet.FormulaParser")
    parser.FormulaConvention = XL_A1
    mapper = doc.createInstance("com.sun.star.sheet.FormulaOpCodeMapper")
    parser.OpCodeMap = mapper.getAvailableMappings(XL_ENGLISH, ALL_GROUPS_EXCEPT_SPECIAL)
    return parser


def narrow(obj: Any, size_name: str, size: int) -> tuple[Any, str, int]:
    """Set a column's Width (or a row's Height) to size; returns what to put back.  Calc
    keeps sizes in twips (1.76/100 mm) and rounds down, so 2/100 mm more make sure the column
    still reaches the chart's edge and the next one is not printed."""
    saved = (obj, size_name, getattr(obj, size_name))
    setattr(obj, size_name, max(size, 0) + 2)
    return saved


def restore(narrowed: list[tuple[Any, str, int]]) -> None:
    # Only the size: switching "optimal height" back on would re-fit the row to LibreOffice's
    # own default (4.87 mm, not the 5.29 mm of an .xlsx row), moving everything below it.
    for obj, size_name, size in reversed(narrowed):
        setattr(obj, size_name, size)


def printed_range(doc: Any) -> tuple[Any, Any]:
    """What Calc's pagination prints of the visible sheets: the cell range and its size in
    1/100 mm.  More than one page on the measuring page means the sheet is too big."""
    pages = doc.getRendererCount(doc, ())
    if pages != 1:
        raise OfficeError(f"the sheet needs {pages} pages of {MEASURING_PAGE // 100000} m "
                          "square; export only a sheet that fits one")
    info = {p.Name: p.Value for p in doc.getRenderer(0, doc, ())}
    return info["SourceRange"], info["CalcPageContentSize"]


def column_of(sheet: Any, x: int) -> int:
    """Index of the column that holds the horizontal position x (1/100 mm from A's left edge):
    Calc prints whole columns, so the page must reach that column's right edge."""
    lo, hi = 0, sheet.Columns.Count - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if sheet.getCellByPosition(mid, 0).Position.X < x:
            lo = mid
        else:
            hi = mid - 1
    return lo


def row_of(sheet: Any, y: int) -> int:
    lo, hi = 0, sheet.Rows.Count - 1
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if sheet.getCellByPosition(0, mid).Position.Y < y:
            lo = mid
        else:
            hi = mid - 1
    return lo


def answer(out: Any, payload: dict[str, Any]) -> None:
    out.write(json.dumps(payload, separators=(",", ":")) + "\n")
    out.flush()


def office_gone(pgid: int, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def orphaned(session: Session | None, pgid: int, profile: str) -> None:
    """The driver went away without saying quit (killed, or its process group was): stop soffice
    here, since it runs in a session of its own and nothing else would, then drop its profile.
    The polite way first, in a thread in case soffice hangs; then SIGTERM, then SIGKILL."""
    if session is not None:
        threading.Thread(target=session.quit, daemon=True).start()
    for sig in (None, signal.SIGTERM, signal.SIGKILL):
        if sig is not None:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pgid, sig)
        if office_gone(pgid, 10 if sig is None else 5):
            break
    shutil.rmtree(profile, ignore_errors=True)


def handle(session: Session, line: str) -> tuple[dict[str, Any], bool]:
    """One request: its answer, and whether it was "quit"."""
    try:
        request = json.loads(line)
        op = request["op"]
        if op == "quit":
            session.quit()
            return {"ok": True, "result": None}, True
        handler = getattr(session, f"op_{op}", None)
        if handler is None:
            raise BadInputError("op", op, "open, close, set, calculate, read, protection, "
                                "save, export_pdf, version, quit")
        return {"ok": True, "result": handler(request.get("args", {}))}, False
    except BadInputError as exc:
        return {"ok": False, "error": {
            "kind": "bad_input", "message": str(exc), "field": exc.field,
            "value": str(exc.value), "allowed": exc.allowed, "reason": exc.reason}}, False
    except Exception as exc:
        traceback.print_exc()
        message = getattr(exc, "Message", "") or str(exc) or type(exc).__name__
        return {"ok": False, "error": {
            "kind": "failed", "message": f"{type(exc).__name__}: {message}"}}, False


def main() -> int:
    # The protocol owns the real stdout; anything else printed goes to the log (stderr).
    out = sys.stdout
    sys.stdout = sys.stderr
    pipe, timeout, office_pgid, profile = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), \
        sys.argv[4]
    session: Session | None = None
    try:
        session = Session(*connect(pipe, timeout))
        ready: dict[str, Any] = {"ok": True, "result": session.op_version({})}
    except Exception as exc:
        traceback.print_exc()
        ready = {"ok": False, "error": {"kind": "failed", "message": str(exc)}}
    try:
        answer(out, ready)
    except OSError:  # the driver died while soffice was starting
        orphaned(session, office_pgid, profile)
        return 1
    if session is None:
        return 1  # the driver has the answer and stops soffice itself
    for line in sys.stdin:
        if not line.strip():
            continue
        reply, done = handle(session, line)
        try:
            answer(out, reply)
        except OSError:  # the driver is gone
            break
        if done:
            return 0
    orphaned(session, office_pgid, profile)
    return 0


if __name__ == "__main__":
    sys.exit(main())
