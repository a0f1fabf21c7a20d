"""The finite-element model: element coefficients, layout, assembly of M and K, damping
matrices C and H, element torques, kinematics, static torques."""

import lazy_loader as _lazy

# Each name is imported on first use, from the module its stub __init__.pyi names.
__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
