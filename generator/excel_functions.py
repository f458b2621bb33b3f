"""The ``formulas`` package's Excel function table, loaded by family on demand.

``formulas`` decides what every Excel function means; gearsheet never reimplements one.  Its
table is built by importing every family at once, and the statistics family imports
scipy.stats, which takes about 0.6 s on this machine: more than a third of the evaluator's time
budget for a 30-tooth workbook, for functions the workbook does not use.  This table holds the
families the thesis's workbook needs; a name it lacks loads the full table, so any function a
user types still means exactly what ``formulas`` says.
"""

from __future__ import annotations

import collections
import importlib
from collections.abc import Callable
from typing import Any

import formulas.functions as ff

_LIGHT = (".info", ".logic", ".math", ".text", ".look")
_installed = False


class _Table(collections.defaultdict[str, Any]):
    def __init__(self, full: Callable[[], dict[str, Any]]) -> None:
        super().__init__(lambda: ff.not_implemented)
        self._full = full
        self._complete = False
        for name in _LIGHT:
            self.update(importlib.import_module(name, ff.__name__).FUNCTIONS)
        self.update(ff.FUNCTIONS)

    def _load_all(self) -> None:
        if not self._complete:
            self._complete = True
            for k, v in self._full().items():
                dict.setdefault(self, k, v)

    def __contains__(self, key: object) -> bool:
        if dict.__contains__(self, key):
            return True
        self._load_all()
        return dict.__contains__(self, key)

    def __missing__(self, key: str) -> Any:
        self._load_all()
        if dict.__contains__(self, key):
            return dict.__getitem__(self, key)
        return super().__missing__(key)


def install() -> None:
    """Make ``formulas`` look functions up in the on-demand table (idempotent)."""
    global _installed
    if _installed:
        return
    full = ff.get_functions
    table = _Table(full)
    ff.get_functions = lambda: table  # type: ignore[assignment]
    _installed = True
