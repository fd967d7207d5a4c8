"""``python -m casing``: the same as the ``casing`` command."""

import sys

from casing.cli import main

sys.exit(main())
