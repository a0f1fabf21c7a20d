"""Damped steady-state forced response: vibratory torque and stress in every element, checks
against limits, frequency response functions (dynamics.md sections 2-4)."""

import lazy_loader as _lazy

# Each name is imported on first use, from the module its stub __init__.pyi names.
__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
