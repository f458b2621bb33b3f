"""gearsheet: spur gears for laser cutters, after J. B. Ferreira's 2002 MIT thesis.

The library never imports the CLI.  ``geometry`` holds the corrected gear math (pure),
``gear`` turns it into cut contours (``drawing``), ``writers`` write them, ``workbook`` writes
the thesis's spreadsheet as live formulas.
"""

__version__ = "0.1.0"
