"""``python -m torvib``: the same as the ``torvib`` command."""

import sys

from .cli import main

sys.exit(main())
