"""Headless LibreOffice Calc, driven over UNO: the workbook checked as a user's Calc computes it.

    with Calc() as calc:                          # one soffice, its own fresh profile
        with calc.open("out/gear.xlsx") as book:  # opened hidden; kept open until closed
            book.set({"Gear!C4": 20, "Gear!C2": 25})  # as typed: numbers, "=..." formulas, text
            book.calculate()                      # calculateAll()
            rows = book.read("Gear!A40:C440")     # list of rows of float | str | CellError | None
            book.save_as("out/gear-lo.xlsx")      # .xlsx carrying LibreOffice's cached values
            book.export_png("Chart", "out/gear-chart.png", dpi=100)

``python -m generator.libreoffice chart IN.xlsx SHEET OUT.png`` and ``... recalc IN OUT.xlsx
[--set Gear!C4=20]`` do the same from the Makefile (exit 2 and one line on stderr on bad input).

How it works.  python3-uno is importable only by Debian's /usr/bin/python3, not by the venv, so
this module imports no UNO: it starts ``soffice --headless`` listening on a private pipe and runs
generator/lo_uno_client.py under the system Python, which connects to it and answers JSON lines
(one request, one answer).  soffice runs in its own process group and is always stopped on the
way out (asked, then SIGTERM, then SIGKILL); if this process dies first, even by SIGKILL, the
client (in a session of its own) sees its stdin end, stops soffice and removes the profile.
Pipe names and profiles are unique per instance, so ``pytest -n 2`` runs two side by side.

LibreOffice 7.4 facts this relies on (see also /work/shared/NOTES.md):
- The recalculation trap: a file that carries cached values (saved by LibreOffice or Excel) whose
  inputs were changed outside it is by default not recalculated on load; dependents keep stale
  values.  The profile is therefore seeded with Calc/Formula/Load OOXMLRecalcMode = ODFRecalcMode
  = 0 ("always recalculate"), and ``calculate()`` (calculateAll) is there for after ``set``.
  tests/test_libreoffice_driver.py shows the trap with an unseeded profile and both defences.
- Macros never run (MacroExecutionMode NEVER_EXECUTE, security level "very high"), external links
  are never updated, and no lock files are written next to the workbook.
- A chart written by openpyxl into a *chartsheet* has a 0 x 0 anchor; LibreOffice imports it with
  no size and draws nothing (resizing it over UNO did not help).  Set ``chart.anchor.ext`` after
  ``Chartsheet.add_chart``; export refuses a zero-size chart by name rather than writing a blank
  picture.  LibreOffice saves a chartsheet back as an ordinary sheet holding the chart.
- Calc prints a sheet in whole columns and rows on its page style's paper (A4 portrait, 2 cm
  margins by default), so a chart wider than 17 cm was cut onto a second page.  ``export_pdf``
  lays the sheet out on a page one metre square, asks Calc's own pagination how large the printed
  range is (getRenderer: CalcPageContentSize, which includes text overflowing a title cell) and
  exports one page of exactly that size plus a margin, at 100 %; the empty column and row in which
  the charts end are narrowed to end with them, for the export only.  (The PDF filter's
  "Selection" with the chart shape gave a blank A4 page; "SinglePageSheets" exported every sheet.)
- One UNO call costs ~60 us over the pipe, so ranges are read in one call (getDataArray) and the
  texts of many error cells (#N/A for unused teeth) come from ERROR.TYPE filled over a scratch
  sheet that is removed again.

A pytest fixture that starts one soffice per test session (per xdist worker), as in
tests/test_libreoffice_driver.py; copy it into a test module or a conftest.py:

    @pytest.fixture(scope="session")
    def calc() -> Iterator[Calc]:
        with Calc() as c:
            yield c

Measured here (2 cores, otherwise idle): soffice start with a fresh profile 0.9-1.4 s; a synthetic
workbook of the thesis's shape (80,003 formulas, 30 teeth x 400 rows) opens in 0.4-0.6 s,
calculateAll 0.07 s, reading all 80,000 cells (43,200 of them #N/A) 0.2-0.4 s, save as .xlsx
0.4 s; stopping soffice 0.2-1.2 s.  So open a workbook once and try many inputs on it; ``set``
costs what LibreOffice's dependency tracking costs for that workbook.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import math
import os
import re
import secrets
import selectors
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import IO, Any, BinaryIO, NoReturn

from .errors import GearsheetError
from .output import check_paths, write_all

CLIENT = Path(__file__).with_name("lo_uno_client.py")
SYSTEM_PYTHON = "/usr/bin/python3"
SAVE_FORMATS = (".xlsx", ".ods")

# Inside soffice a load of the 30-tooth workbook takes ~1 s and calculateAll 0.1 s; these limits
# only catch a hung or crashed office.
START_TIMEOUT = 60.0
CALL_TIMEOUT = 300.0
STOP_TIMEOUT = 10.0

_PROFILE = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry"
 xmlns:xs="http://www.w3.org/2001/XMLSchema"
 xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
{items}
</oor:items>
"""
_ITEM = ('<item oor:path="{path}"><prop oor:name="{name}" oor:op="fuse">'
         '<value>{value}</value></prop></item>')
# 0 = always recalculate on load; LibreOffice's default (1 = never; 2 = prompt) keeps cached values.
_RECALC_ALWAYS = [("/org.openoffice.Office.Calc/Formula/Load", "OOXMLRecalcMode", "0"),
                  ("/org.openoffice.Office.Calc/Formula/Load", "ODFRecalcMode", "0")]
_SAFE = [("/org.openoffice.Office.Common/Security/Scripting", "MacroSecurityLevel", "3"),
         ("/org.openoffice.Office.Common/Security/Scripting", "DisableMacrosExecution", "true"),
         ("/org.openoffice.Office.Common/Misc", "UseLocking", "false")]

_CELLS = re.compile(r"\$?[A-Za-z]{1,3}\$?[0-9]{1,7}(:\$?[A-Za-z]{1,3}\$?[0-9]{1,7})?")


class LibreOfficeError(RuntimeError):
    """LibreOffice is missing, did not start, crashed, hung or could not do what was asked."""


@dataclass(frozen=True)
class CellError:
    """A cell whose formula gives an error, by the text Calc shows: "#N/A", "#DIV/0!",
    "#VALUE!", "Err:502" ..."""

    text: str


Value = float | str | CellError | None
"""What ``read`` gives for a cell: a number, text, an error, or None for an empty cell."""

CellInput = float | int | str | None
"""What ``set`` types into a cell: a number, a formula "=..." in Excel's notation (commas between
arguments, Sheet!A1 references), other text, or None to empty it."""


@dataclass(frozen=True)
class Validation:
    """A cell's data validation as LibreOffice reads it (com.sun.star.sheet.TableValidation).
    ``type`` is ANY, WHOLE, DECIMAL, DATE, TIME, TEXT_LEN, LIST or CUSTOM; ``operator`` BETWEEN,
    GREATER_EQUAL, ...; ``error_style`` STOP, WARNING, INFO or MACRO."""

    type: str
    operator: str
    formula1: str
    formula2: str
    allow_blank: bool
    show_input: bool
    input_title: str
    input_message: str
    show_error: bool
    error_title: str
    error_message: str
    error_style: str


@dataclass(frozen=True)
class Protection:
    """A cell's protection: ``locked`` takes effect only while ``sheet_protected``."""

    locked: bool
    hidden: bool
    formula_hidden: bool
    sheet_protected: bool
    validation: Validation | None


@dataclass(frozen=True)
class Page:
    """The exported page: its size, the margin, and each drawing object (chart) on it as
    (x, y, width, height), all in mm from the page's top left corner."""

    width_mm: float
    height_mm: float
    margin_mm: float
    shapes_mm: tuple[tuple[float, float, float, float], ...]

    def pixels(self, dpi: float) -> tuple[int, int]:
        """The PNG size pdftoppm gives at dpi (it rounds the page up to whole pixels)."""
        return _ceil_px(self.width_mm, dpi), _ceil_px(self.height_mm, dpi)


def _ceil_px(mm: float, dpi: float) -> int:
    # pdftoppm: ceil(points * dpi / 72); the PDF page size is in points, 1 mm = 72 / 25.4 pt.
    points = round(mm * 72 / 25.4, 3)
    return int(-(-points * dpi // 72))


def split_ref(ref: str) -> tuple[str, str]:
    """ "Gear!C4" -> ("Gear", "C4"); "'My sheet'!A1:B9" -> ("My sheet", "A1:B9")."""
    sheet, bang, cells = ref.rpartition("!")
    if len(sheet) >= 2 and sheet[0] == sheet[-1] == "'":
        sheet = sheet[1:-1].replace("''", "'")
    if not bang or not sheet or not _CELLS.fullmatch(cells):
        raise GearsheetError("cell", ref, "SHEET!A1 or SHEET!A1:C9 (quote a sheet name with "
                             "spaces: 'My sheet'!A1)")
    return sheet, cells.upper()


class Calc:
    """One headless soffice with a fresh profile, for the life of a ``with`` block.

    ``recalc_on_load=False`` leaves LibreOffice's default load settings (never recalculate a
    file with cached values): only for showing the recalculation trap.
    """

    def __init__(self, *, recalc_on_load: bool = True, start_timeout: float = START_TIMEOUT,
                 call_timeout: float = CALL_TIMEOUT, soffice: str = "soffice",
                 python: str = SYSTEM_PYTHON) -> None:
        self.recalc_on_load = recalc_on_load
        self.start_timeout = start_timeout
        self.call_timeout = call_timeout
        self.soffice = soffice
        self.python = python
        self.version = ""
        self.start_seconds = 0.0
        self._profile: Path | None = None
        self._pipe = ""
        self._office: subprocess.Popen[bytes] | None = None
        self._client: subprocess.Popen[bytes] | None = None
        self._reader: _LineReader | None = None
        self._logs: list[IO[bytes]] = []

    # -- life cycle ------------------------------------------------------------------------

    def __enter__(self) -> Calc:
        self.start()
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def start(self) -> None:
        if self._office is not None:
            return
        soffice = shutil.which(self.soffice)
        if soffice is None:
            raise LibreOfficeError(f"{self.soffice!r} not found: install LibreOffice Calc "
                                   "(Debian: libreoffice-calc python3-uno)")
        if not os.access(self.python, os.X_OK):
            raise LibreOfficeError(f"{self.python} not found: UNO needs the system Python "
                                   "with python3-uno")
        t0 = time.perf_counter()
        self._profile = Path(tempfile.mkdtemp(prefix="gearsheet-lo-"))
        try:
            self._spawn(soffice, self._profile)
            ready = self._await_start()
            if not ready.get("ok"):
                raise LibreOfficeError(
                    f"LibreOffice did not start: {ready['error']['message']}{self._log_tail()}")
            self.version = str(ready["result"])
        except BaseException:
            self.close()
            raise
        self.start_seconds = time.perf_counter() - t0

    def _await_start(self) -> dict[str, Any]:
        """The client's first line, watching soffice meanwhile: if it dies (a broken install, a
        bad profile) the client would otherwise keep trying to connect until the timeout."""
        assert self._reader is not None and self._office is not None
        deadline = time.monotonic() + self.start_timeout
        while time.monotonic() < deadline:
            line = self._reader.readline(0.25)
            if line is not None:
                self._reader.push_back(line)
                return self._receive(0, "start")
            if self._office.poll() is not None:
                self._fail(f"soffice ({self.soffice}) exited with status "
                           f"{self._office.returncode} before UNO connected")
        self._fail(f"no UNO connection within {self.start_timeout:g} s")

    def _spawn(self, soffice: str, profile: Path) -> None:
        user = profile / "user"
        user.mkdir()
        settings = _SAFE + (_RECALC_ALWAYS if self.recalc_on_load else [])
        items = "\n".join(_ITEM.format(path=p, name=n, value=v) for p, n, v in settings)
        (user / "registrymodifications.xcu").write_text(_PROFILE.format(items=items),
                                                        encoding="utf-8")
        pipe = f"gearsheet_{os.getpid()}_{secrets.token_hex(6)}"
        self._pipe = pipe
        # soffice's own temporary files go inside the profile, removed with it even after a kill
        scratch = profile / "tmp"
        scratch.mkdir()
        env = {**os.environ, "TMPDIR": str(scratch)}
        office_log = open(profile / "soffice.log", "wb")  # noqa: SIM115 (closed in close())
        client_log = open(profile / "client.log", "wb")  # noqa: SIM115
        self._logs = [office_log, client_log]
        self._office = subprocess.Popen(
            [soffice, f"-env:UserInstallation={profile.as_uri()}", "--headless", "--invisible",
             "--norestore", "--nologo", "--nodefault", "--nolockcheck",
             f"--accept=pipe,name={pipe};urp;"],
            stdin=subprocess.DEVNULL, stdout=office_log, stderr=office_log, env=env,
            start_new_session=True)  # its own process group: stopped as one, oosplash and all
        # The client gets a session of its own too: when the driver's process group is killed
        # (Ctrl-C, a job's `kill -- -PGID`), it survives to see stdin end and stop soffice.
        self._client = subprocess.Popen(
            [self.python, str(CLIENT), pipe, str(self.start_timeout), str(self._office.pid),
             str(profile)],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=client_log,
            start_new_session=True)
        assert self._client.stdout is not None
        self._reader = _LineReader(self._client.stdout)

    def close(self, graceful: bool = True) -> None:
        """Close every document, stop soffice (ask, SIGTERM, SIGKILL) and remove the profile.
        Safe to call twice and after a failure.  ``graceful=False`` (after a hang or a crash)
        starts at SIGTERM."""
        client, office = self._client, self._office
        self._client = self._office = None
        if client is not None:
            if graceful and client.poll() is None and client.stdin is not None:
                with contextlib.suppress(OSError, ValueError):
                    client.stdin.write(b'{"op":"quit"}\n')
                    client.stdin.flush()
                with contextlib.suppress(OSError):
                    client.stdin.close()
            _stop(client, STOP_TIMEOUT, group=False, ask=graceful)
            if client.stdout is not None:
                client.stdout.close()
        if office is not None:
            _stop(office, STOP_TIMEOUT, group=True, ask=graceful)
            for socket in self._sockets():
                with contextlib.suppress(OSError):
                    socket.unlink()
        for log in self._logs:
            log.close()
        self._logs = []
        self._reader = None
        if self._profile is not None:
            shutil.rmtree(self._profile, ignore_errors=True)
            self._profile = None

    def _sockets(self) -> list[Path]:
        """The sockets soffice makes in /tmp (whatever TMPDIR says): the --accept pipe and the
        one-office-per-profile pipe, named by an MD5 of the profile URL in UTF-16 with each byte
        in unpadded hex (desktop/source/app/officeipcthread.cxx).  A clean exit removes both;
        a killed soffice leaves them behind."""
        if self._profile is None:
            return []
        digest = hashlib.md5(self._profile.as_uri().encode("utf-16-le"),
                             usedforsecurity=False).digest()
        uid = os.getuid()
        return [Path(f"/tmp/OSL_PIPE_{uid}_{self._pipe}"),
                Path(f"/tmp/OSL_PIPE_{uid}_SingleOfficeIPC_" + "".join(f"{b:x}" for b in digest))]

    # -- protocol --------------------------------------------------------------------------

    def call(self, op: str, args: Mapping[str, Any] | None = None,
             timeout: float | None = None) -> Any:
        """One request to the UNO client; its answer's result.  Bad input named by the client
        (sheet, cell, path) raises GearsheetError, anything else LibreOfficeError."""
        client = self._client
        if client is None or client.stdin is None:
            raise LibreOfficeError("LibreOffice is not running (use `with Calc() as calc:`)")
        line = json.dumps({"op": op, "args": dict(args or {})}, separators=(",", ":"))
        try:
            client.stdin.write(line.encode() + b"\n")
            client.stdin.flush()
        except OSError as exc:
            self._fail(f"could not send {op!r} to the UNO client ({exc})")
        answer = self._receive(self.call_timeout if timeout is None else timeout, op)
        if answer.get("ok"):
            return answer.get("result")
        error = answer.get("error", {})
        if error.get("kind") == "bad_input":
            raise GearsheetError(error["field"], error["value"], error["allowed"],
                                 reason=error.get("reason", ""))
        raise LibreOfficeError(f"LibreOffice failed at {op!r}: {error.get('message')}")

    def _receive(self, timeout: float, what: str) -> dict[str, Any]:
        assert self._reader is not None
        line = self._reader.readline(timeout)
        if line is None:
            self._fail(f"no answer to {what!r} within {timeout:g} s")
        if not line:
            self._fail(f"the UNO client ended during {what!r}")
        try:
            answer = json.loads(line)
        except ValueError:
            self._fail(f"the UNO client sent something that is not JSON during {what!r}")
        if not isinstance(answer, dict):
            self._fail(f"the UNO client sent an unexpected answer during {what!r}")
        return answer

    def _fail(self, message: str) -> NoReturn:
        office = self._office
        status = ""
        if office is not None and office.poll() is not None:
            status = f"; soffice exited with status {office.returncode}"
        tail = self._log_tail()
        self.close(graceful=False)
        raise LibreOfficeError(f"{message}{status}; LibreOffice stopped{tail}")

    def _log_tail(self) -> str:
        if self._profile is None:
            return ""
        lines: list[str] = []
        for name in ("client.log", "soffice.log"):
            with contextlib.suppress(OSError):
                text = (self._profile / name).read_text(errors="replace")
                lines += [f"{name}: {t}" for t in text.strip().splitlines()[-3:]
                          if "javaldx" not in t]
        return (" (" + " | ".join(lines) + ")") if lines else ""

    # -- documents -------------------------------------------------------------------------

    def open(self, path: str | os.PathLike[str]) -> Workbook:
        """Open a workbook hidden.  A missing or unreadable file raises GearsheetError naming
        it.  With the seeded profile the load recalculates every formula."""
        result = self.call("open", {"path": os.fspath(path)})
        return Workbook(self, int(result["doc"]), Path(path), tuple(result["sheets"]))


class Workbook:
    """An open document in a running Calc.  Cell references are "Sheet!A1" / "Sheet!A1:C9"."""

    def __init__(self, calc: Calc, doc: int, path: Path, sheets: tuple[str, ...]) -> None:
        self.calc = calc
        self.doc = doc
        self.path = path
        self.sheets = sheets
        self._open = True

    def __enter__(self) -> Workbook:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def _call(self, op: str, **args: Any) -> Any:
        if not self._open:
            raise LibreOfficeError(f"{self.path} is closed")
        return self.calc.call(op, {"doc": self.doc, **args})

    def close(self) -> None:
        if self._open and self.calc._client is not None:
            self._call("close")
        self._open = False

    def set(self, values: Mapping[str, CellInput]) -> None:
        """Type values into cells, in the order given.  Recalculates only what LibreOffice's
        autocalculation does; call ``calculate()`` before reading to be sure."""
        cells = []
        for ref, value in values.items():
            sheet, cell = split_ref(ref)
            if isinstance(value, bool) or not isinstance(value, (int, float, str, type(None))):
                raise GearsheetError(ref, value, "a number, text, a formula '=...' or None")
            if isinstance(value, float) and not math.isfinite(value):
                raise GearsheetError(ref, value, "a finite number")
            cells.append([sheet, cell, value])
        self._call("set", cells=cells)

    def calculate(self) -> float:
        """calculateAll(): every formula, dirty or not.  Returns the seconds it took."""
        return float(self._call("calculate"))

    def read(self, ref: str) -> list[list[Value]]:
        """The rectangle's values, row by row."""
        return self.read_many([ref])[0]

    def read_many(self, refs: Sequence[str]) -> list[list[list[Value]]]:
        """Several rectangles in one round trip."""
        ranges = [list(split_ref(r)) for r in refs]
        return [_values(block) for block in self._call("read", ranges=ranges)]

    def formulas(self, ref: str) -> list[list[str | None]]:
        """The rectangle's formulas in Excel's notation ("=IF(A3>1,A3,NA())"), None where a cell
        holds no formula.  Costs two UNO calls per formula cell (~0.1 ms)."""
        block = self._call("read", ranges=[list(split_ref(ref))], formulas=True)[0]
        return [list(row) for row in block["formulas"]]

    def protection(self, ref: str) -> Protection:
        """Cell protection, sheet protection and data validation of one cell."""
        raw = self._call("protection", cells=[list(split_ref(ref))])[0]
        v = raw["validation"]
        return Protection(locked=raw["locked"], hidden=raw["hidden"],
                          formula_hidden=raw["formula_hidden"],
                          sheet_protected=raw["sheet_protected"],
                          validation=None if v is None else Validation(**v))

    def save_as(self, path: str | os.PathLike[str]) -> Path:
        """Store a copy as .xlsx (filter "Calc MS Excel 2007 XML", so the file carries
        LibreOffice's cached values) or .ods; all or nothing.  The open document is unchanged."""
        out = check_paths([os.fspath(path)], SAVE_FORMATS, option="save_as")[0]
        with tempfile.TemporaryDirectory(prefix="gearsheet-lo-save-") as tmp:
            staged = Path(tmp) / f"book{out.suffix.lower()}"
            self._call("save", path=str(staged), format=out.suffix.lower()[1:])
            data = staged.read_bytes()
        _write(out, data)
        return out

    def export_pdf(self, sheet: str, path: str | os.PathLike[str],
                   margin_mm: float = 5.0) -> Page:
        """One sheet on one PDF page sized to hold its cells and charts at 100 % plus the
        margin (the other sheets are left out).  All or nothing."""
        out = check_paths([os.fspath(path)], (".pdf",), option="export_pdf")[0]
        with tempfile.TemporaryDirectory(prefix="gearsheet-lo-pdf-") as tmp:
            page = self._export(sheet, Path(tmp) / "sheet.pdf", margin_mm)
            data = (Path(tmp) / "sheet.pdf").read_bytes()
        _write(out, data)
        return page

    def export_png(self, sheet: str, path: str | os.PathLike[str], dpi: int = 150,
                   margin_mm: float = 5.0) -> Page:
        """``export_pdf`` rendered by poppler's pdftoppm at dpi: the chart as LibreOffice drew
        it, at true size (``Page.pixels(dpi)`` is the PNG's size).  All or nothing."""
        out = check_paths([os.fspath(path)], (".png",), option="export_png")[0]
        if not 10 <= dpi <= 1200:
            raise GearsheetError("dpi", dpi, "10 to 1200")
        pdftoppm = shutil.which("pdftoppm")
        if pdftoppm is None:
            raise LibreOfficeError("pdftoppm not found: install poppler-utils")
        with tempfile.TemporaryDirectory(prefix="gearsheet-lo-png-") as tmp:
            pdf = Path(tmp) / "sheet.pdf"
            page = self._export(sheet, pdf, margin_mm)
            run = subprocess.run([pdftoppm, "-png", "-r", str(dpi), "-singlefile", str(pdf),
                                  str(Path(tmp) / "sheet")], capture_output=True, timeout=120)
            png = Path(tmp) / "sheet.png"
            if run.returncode != 0 or not png.is_file():
                raise LibreOfficeError(f"pdftoppm failed on the exported sheet {sheet!r}: "
                                       f"{run.stderr.decode(errors='replace').strip()}")
            data = png.read_bytes()
        _write(out, data)
        return page

    def _export(self, sheet: str, pdf: Path, margin_mm: float) -> Page:
        if not 0 <= margin_mm <= 50:
            raise GearsheetError("margin_mm", margin_mm, "0 to 50")
        raw = self._call("export_pdf", sheet=sheet, path=str(pdf), margin_mm=margin_mm)
        width, height = raw["page_mm"]
        return Page(width_mm=width, height_mm=height, margin_mm=raw["margin_mm"],
                    shapes_mm=tuple((x, y, w, h) for x, y, w, h in raw["shapes_mm"]))


def _write(path: Path, data: bytes) -> None:
    """Through output.write_all: a temporary file beside path, renamed into place."""
    def render(stream: BinaryIO) -> None:
        stream.write(data)
    write_all([(path, render)])


def _values(block: Mapping[str, Any]) -> list[list[Value]]:
    rows: list[list[Value]] = [list(row) for row in block["values"]]
    for r, c, text in block["errors"]:
        rows[r][c] = CellError(str(text))
    return rows


class _LineReader:
    """Lines from a pipe with a deadline (a hung soffice must not hang the tests)."""

    def __init__(self, stream: IO[bytes]) -> None:
        self.fd = stream.fileno()
        self.buffer = b""
        self.selector = selectors.DefaultSelector()
        self.selector.register(self.fd, selectors.EVENT_READ)

    def push_back(self, line: bytes) -> None:
        self.buffer = line + b"\n" + self.buffer

    def readline(self, timeout: float) -> bytes | None:
        """A line without its newline, b"" at end of stream, None on timeout."""
        deadline = time.monotonic() + timeout
        while b"\n" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not self.selector.select(left):
                return None
            chunk = os.read(self.fd, 1 << 20)
            if not chunk:
                return b""
            self.buffer += chunk
        line, _, self.buffer = self.buffer.partition(b"\n")
        return line


def _stop(proc: subprocess.Popen[bytes], timeout: float, group: bool, ask: bool) -> None:
    """Wait for proc to end by itself (when ``ask``: it was asked to quit), then SIGTERM, then
    SIGKILL, each with ``timeout``; with
    ``group`` its whole process group (soffice is a script that becomes oosplash, which starts
    soffice.bin, and the group outlives its leader until soffice.bin is gone)."""
    signals = (None, signal.SIGTERM, signal.SIGKILL) if ask else (signal.SIGTERM, signal.SIGKILL)
    for sig in signals:
        if sig is not None:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                if group:
                    os.killpg(proc.pid, sig)
                else:
                    proc.send_signal(sig)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if proc.poll() is not None and not (group and _group_alive(proc.pid)):
                return
            time.sleep(0.02)


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


# -- command line ------------------------------------------------------------------------------

def _parse_set(items: Sequence[str]) -> dict[str, CellInput]:
    values: dict[str, CellInput] = {}
    for item in items:
        ref, eq, text = item.partition("=")
        if not eq:
            raise GearsheetError("--set", item, "SHEET!CELL=VALUE, e.g. Gear!C4=20")
        split_ref(ref)
        try:
            values[ref] = float(text)
        except ValueError:
            values[ref] = text
    return values


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m generator.libreoffice",
        description="Headless LibreOffice Calc: recalculate a workbook or draw a chart sheet.")
    sub = parser.add_subparsers(dest="command", required=True)
    chart = sub.add_parser("chart", help="render one sheet (a chart) to PNG as Calc draws it")
    chart.add_argument("workbook")
    chart.add_argument("sheet")
    chart.add_argument("png")
    chart.add_argument("--dpi", type=int, default=100)
    chart.add_argument("--margin-mm", type=float, default=5.0)
    recalc = sub.add_parser("recalc", help="open, set cells, recalculate, save as .xlsx/.ods")
    recalc.add_argument("workbook")
    recalc.add_argument("out")
    for p in (chart, recalc):
        p.add_argument("--set", action="append", default=[], metavar="SHEET!CELL=VALUE",
                       help="type VALUE into the cell first (repeatable)")
    args = parser.parse_args(argv)
    try:
        values = _parse_set(args.set)
        if args.command == "chart":
            check_paths([args.png], (".png",), option="PNG")
        else:
            check_paths([args.out], SAVE_FORMATS, option="OUT")
        if not Path(args.workbook).is_file():
            raise GearsheetError("WORKBOOK", args.workbook, "an existing .xlsx or .ods file")
        with Calc() as calc, calc.open(args.workbook) as book:
            if values:
                book.set(values)
            book.calculate()
            if args.command == "chart":
                page = book.export_png(args.sheet, args.png, dpi=args.dpi,
                                       margin_mm=args.margin_mm)
                w, h = page.pixels(args.dpi)
                print(f"{args.png}: sheet {args.sheet!r}, {page.width_mm:g} x "
                      f"{page.height_mm:g} mm, {w} x {h} px")
            else:
                print(book.save_as(args.out))
    except GearsheetError as err:
        print(f"gearsheet: error: {err}", file=sys.stderr)
        return 2
    except LibreOfficeError as err:
        print(f"gearsheet: LibreOffice: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
