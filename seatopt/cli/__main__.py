"""``python -m seatopt.cli``: the ``seatopt`` command."""

import sys

from . import main

sys.exit(main())
