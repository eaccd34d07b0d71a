"""``python -m foonlogic``: the same command line as ``foonlogic``."""

import sys

from .cli import main

sys.exit(main())
