"""The ``torvib`` command: the only place that prints or exits.

Each sub-command lives in a module of its own with ``add_parser(subparsers)`` and a
``run(args)`` that returns the exit status.
"""

from .main import main

__all__ = ["main"]
