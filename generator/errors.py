"""The project's one error type.

Every refusal names the field (a command-line option, a workbook cell, a file), the value that was
given and what would have been allowed, so the CLI can print it as one line and exit 2.
"""

from __future__ import annotations


class GearsheetError(ValueError):
    """A bad parameter, cell or file.

    ``field`` is what the user would look for (``--teeth``, ``Gear!C4``, ``gear.xlsx``), ``value``
    what was found, ``allowed`` the range or rule it broke.  ``str(err)`` is the one-line message.
    """

    def __init__(self, field: str, value: object, allowed: str, reason: str = "") -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        self.reason = reason
        super().__init__(self.message)

    @property
    def message(self) -> str:
        value = _show(self.value)
        why = f" {self.reason};" if self.reason else ""
        return f"{self.field}: {value} is not allowed;{why} allowed: {self.allowed}"


def _show(value: object) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return repr(value)
    return str(value)
