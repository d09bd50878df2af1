"""``python -m epiplan`` is the ``epiplan`` command."""

import sys

from del_core.cli import main

sys.exit(main())
