"""DXF cut file: one closed LWPOLYLINE per contour on layer OUTLINE or HOLE, drawing units set
($INSUNITS 1 = inches, 4 = millimetres), gear centre at the origin as CAD users expect.

ezdxf stamps creation times and random GUIDs into every file; its option for fixed metadata is
switched on while writing so that the same gear always gives the same bytes.
"""

from __future__ import annotations

import io
from typing import BinaryIO

import ezdxf

from ..drawing import Drawing
from . import WriteOptions

_INSUNITS = {"in": 1, "mm": 4}
_MEASUREMENT = {"in": 0, "mm": 1}
_LAYERS = {"outline": "OUTLINE", "hole": "HOLE", "plate": "PLATE"}


def dxf_document(drawing: Drawing, options: WriteOptions) -> ezdxf.document.Drawing:
    unit = options.units.name
    k = options.units.per_inch
    doc = ezdxf.new("R2010", setup=False)
    doc.header["$INSUNITS"] = _INSUNITS[unit]
    doc.header["$MEASUREMENT"] = _MEASUREMENT[unit]
    for name in sorted(set(_LAYERS.values())):
        doc.layers.add(name)
    msp = doc.modelspace()
    for contour in drawing.contours:
        pts = contour.vertices * k
        msp.add_lwpolyline(
            [(round(float(x), 6), round(float(y), 6)) for x, y in pts],
            format="xy",
            close=True,
            dxfattribs={"layer": _LAYERS[contour.role]},
        )
    return doc


def write(stream: BinaryIO, drawing: Drawing, options: WriteOptions) -> None:
    saved = ezdxf.options.write_fixed_meta_data_for_testing
    ezdxf.options.write_fixed_meta_data_for_testing = True
    try:
        doc = dxf_document(drawing, options)
        text = io.StringIO()
        doc.write(text)
    finally:
        ezdxf.options.write_fixed_meta_data_for_testing = saved
    stream.write(text.getvalue().encode("utf-8"))
