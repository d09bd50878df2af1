"""``python -m epiplan`` is the ``epiplan`` command."""

import sys

from epiplan.cli import main

sys.exit(main())
