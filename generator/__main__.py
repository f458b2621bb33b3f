"""``python -m generator`` is the ``gearsheet`` command."""

import sys

from .cli import main

sys.exit(main())
