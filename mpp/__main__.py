"""``python -m mpp``: the same as the ``mpp`` command."""

import sys

from mpp.cli import main

sys.exit(main())
