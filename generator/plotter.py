"""Plotter facts from ``template/plotter.toml`` (plotter unit, margin, pen, arc chord range)."""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import cache
from pathlib import Path

TEMPLATE_DIR = Path(__file__).resolve().parent.parent / "template"


@dataclass(frozen=True)
class Plotter:
    units_per_inch: int
    margin_in: float
    spacing_in: float
    pen: int
    arc_chord_min_deg: float
    arc_chord_max_deg: float
    points_per_command: int

    @property
    def rounding_in(self) -> float:
        """Largest distance a point moves when rounded to whole plotter units: half a diagonal."""
        return math.sqrt(2) / 2 / self.units_per_inch


@cache
def plotter() -> Plotter:
    with open(TEMPLATE_DIR / "plotter.toml", "rb") as f:
        data = tomllib.load(f)
    return Plotter(**data)
