"""Transient torsional analysis: start-up, short circuit, load steps, fatigue (dynamics.md 5-6).

One function, :func:`transient`, integrates a model's ``transient`` section and returns a
frozen :class:`Transient`.
"""

import lazy_loader as _lazy

# Each name is imported on first use, from the module its stub __init__.pyi names.
__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
