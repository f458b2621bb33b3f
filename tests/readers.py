"""Read cut files back with readers the project did not write.

- HPGL: ezdxf's HPGL/2 reader (``ezdxf.addons.hpgl2.api``) and Debian's ``hp2xx``.  Both give
  polylines; consecutive polylines that continue one another are chained into one path, and a
  path that ends where it began is a closed contour.  Both readers translate the plot to their
  own origin, so geometry is compared after finding the gear's centre, never by absolute
  position; absolute coordinates are checked on the text itself (``hpgl_commands``).
- DXF: ezdxf (closed LWPOLYLINEs, header variables, ``doc.audit()``).
- SVG: the standard library's XML parser.

All HPGL geometry is returned in plotter units, 1016 per inch exactly (the HPGL/1 plotter unit is
0.025 mm).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import ezdxf
import numpy as np
from ezdxf.addons.hpgl2 import api as hpgl2

PLU_PER_INCH = 1016
HPGL2_ENTRY = b"\x1b%-1B"  # PCL's "enter HPGL/2": ezdxf's reader wants it before HPGL/1 data
# hp2xx -t writes SVG in points, 72 to the inch
HP2XX_PT_PER_PLU = 72 / PLU_PER_INCH

HP2XX = shutil.which("hp2xx")


# ---- HPGL text --------------------------------------------------------------------------------

_COMMAND = re.compile(r"([A-Z]{2})([^;A-Z]*)")


def hpgl_commands(text: str) -> list[tuple[str, list[str]]]:
    """The file as (mnemonic, parameters) in order.  Whitespace between commands is allowed by
    HPGL; anything else that is not a two-letter mnemonic with numbers is reported as '??'."""
    out: list[tuple[str, list[str]]] = []
    for raw in text.split(";"):
        stmt = raw.strip()
        if not stmt:
            continue
        m = _COMMAND.fullmatch(stmt)
        if m is None:
            out.append(("??", [stmt]))
            continue
        params = [p.strip() for p in m.group(2).split(",")] if m.group(2).strip() else []
        out.append((m.group(1), params))
    return out


def pen_strokes(text: str) -> list[np.ndarray]:
    """PU/PD strokes of a lines-only HPGL/1 file (PA mode), as integer point arrays: a stroke
    starts at a PU position and collects every PD point after it.  Used for the checks a
    drawing reader would hide (integers, order, non-negative, closing), not for measuring."""
    strokes: list[list[tuple[int, int]]] = []
    for cmd, params in hpgl_commands(text):
        if cmd not in ("PU", "PD") or not params:
            continue
        vals = [int(v) for v in params]
        pts = list(zip(vals[0::2], vals[1::2], strict=True))
        if cmd == "PU":
            strokes.append([pts[-1]])
        else:
            strokes[-1].extend(pts)
    return [np.array(s, dtype=np.int64) for s in strokes]


# ---- chaining polylines into contours ---------------------------------------------------------

def chain(polylines: list[np.ndarray], gap: float) -> list[np.ndarray]:
    """Join polylines that continue one another (next start within ``gap`` of the last end) and
    return each path as a ring without its closing point.  Raises if a path does not close."""
    paths: list[list[np.ndarray]] = []
    for line in polylines:
        if len(line) == 0:
            continue
        if paths and np.hypot(*(paths[-1][-1][-1] - line[0])) <= gap:
            paths[-1].append(line[1:] if np.all(paths[-1][-1][-1] == line[0]) else line)
        else:
            paths.append([line])
    rings = []
    for parts in paths:
        pts = np.concatenate(parts)
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.hypot(*(pts[1:] - pts[:-1]).T) > 1e-9
        pts = pts[keep]
        if np.hypot(*(pts[-1] - pts[0])) > gap:
            raise AssertionError(f"path from {pts[0]} ends at {pts[-1]}: not closed")
        if np.hypot(*(pts[-1] - pts[0])) <= 1e-9:
            pts = pts[:-1]
        rings.append(pts)
    return rings


# ---- ezdxf's HPGL/2 reader --------------------------------------------------------------------

def ezdxf_hpgl(data: bytes) -> list[np.ndarray]:
    """Contours as ezdxf's HPGL/2 reader draws them, plotter units (its own origin).  It splits
    a path into one entity per PD command (LWPOLYLINE, or LINE for a single point) and draws AA
    arcs as polylines of its own."""
    doc = hpgl2.to_dxf(HPGL2_ENTRY + data)
    lines: list[np.ndarray] = []
    for e in doc.modelspace():
        kind = e.dxftype()
        if kind == "LWPOLYLINE":
            lines.append(np.array([(x, y) for x, y in e.get_points("xy")], dtype=float))
        elif kind == "LINE":
            lines.append(np.array([tuple(e.dxf.start)[:2], tuple(e.dxf.end)[:2]], dtype=float))
        elif kind != "SOLID":  # the page background
            raise AssertionError(f"unexpected {kind} from ezdxf's HPGL/2 reader")
    # an arc's own end point may miss the writer's rounded end point by under a unit
    return chain(lines, gap=1.5)


# ---- hp2xx ------------------------------------------------------------------------------------

_NUMBER = re.compile(r"-?\d+(?:\.\d+)?")


def hp2xx_svg(data: bytes) -> str:
    assert HP2XX is not None, "hp2xx is not installed (Debian package hp2xx)"
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "in.plt"
        dst = Path(tmp) / "out.svg"
        src.write_bytes(data)
        proc = subprocess.run([HP2XX, "-q", "-t", "-m", "svg", "-f", str(dst), str(src)],
                              capture_output=True, timeout=60, check=False)
        assert proc.returncode == 0, proc.stderr.decode(errors="replace")
        return dst.read_text()


def hp2xx_hpgl(data: bytes) -> list[np.ndarray]:
    """Contours as hp2xx draws them at true size (``-t``), converted from its SVG points back
    to plotter units with y up again.  hp2xx writes three decimals of a point, 0.014 units."""
    svg = hp2xx_svg(data)
    lines = []
    for d in re.findall(r'<path d="([^"]*)"', svg):
        nums = np.array([float(v) for v in _NUMBER.findall(d)]).reshape(-1, 2)
        nums[:, 1] *= -1
        lines.append(nums / HP2XX_PT_PER_PLU)
    return chain(lines, gap=1.5)


# ---- DXF --------------------------------------------------------------------------------------

@dataclass
class DxfReadBack:
    insunits: int
    audit_errors: list[str]
    audit_fixes: list[str]
    polylines: list[tuple[str, bool, np.ndarray]]  # layer, closed, vertices
    other_entities: list[str]


def read_dxf(path: Path) -> DxfReadBack:
    doc = ezdxf.readfile(str(path))
    auditor = doc.audit()
    polylines = []
    other = []
    for e in doc.modelspace():
        if e.dxftype() == "LWPOLYLINE":
            pts = np.array([(x, y) for x, y in e.get_points("xy")], dtype=float)
            polylines.append((e.dxf.layer, bool(e.closed), pts))
        else:
            other.append(e.dxftype())
    return DxfReadBack(
        insunits=int(doc.header.get("$INSUNITS", 0)),
        audit_errors=[str(x.message) for x in auditor.errors],
        audit_fixes=[str(x.message) for x in auditor.fixes],
        polylines=polylines,
        other_entities=other,
    )


# ---- SVG --------------------------------------------------------------------------------------

@dataclass
class SvgReadBack:
    width: float
    height: float
    unit: str
    viewbox: tuple[float, float, float, float]
    paths: list[tuple[str, np.ndarray]]  # class, ring in user units with y up


def read_svg(path: Path) -> SvgReadBack:
    root = ET.parse(path).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    assert root.tag == f"{ns}svg", root.tag
    m_w = re.fullmatch(r"([0-9.]+)(in|mm)", root.attrib["width"])
    m_h = re.fullmatch(r"([0-9.]+)(in|mm)", root.attrib["height"])
    assert m_w and m_h, (root.attrib["width"], root.attrib["height"])
    assert m_w.group(2) == m_h.group(2)
    vb = tuple(float(v) for v in root.attrib["viewBox"].split())
    assert len(vb) == 4
    paths = []
    for el in root.iter(f"{ns}path"):
        d = el.attrib["d"].strip()
        assert d.startswith("M") and d.endswith("Z"), d[:40]
        nums = np.array([float(v) for v in _NUMBER.findall(d)]).reshape(-1, 2)
        nums[:, 1] = vb[1] + vb[3] - nums[:, 1]  # y down in SVG
        paths.append((el.attrib.get("class", ""), nums))
    return SvgReadBack(float(m_w.group(1)), float(m_h.group(1)), m_w.group(2),
                       (vb[0], vb[1], vb[2], vb[3]), paths)
