"""``python -m pyd3d9 …``: the command-line tools (see `pyd3d9.cli`)."""

import sys

from .cli import main

sys.exit(main())
