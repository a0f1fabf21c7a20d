"""The model and its file: dataclasses in SI, unit strings, model files in and out, checks.

The lowest stage: imports nothing from the rest of torvib but :mod:`torvib.errors`.
"""

import lazy_loader as _lazy

# Each name is imported on first use, from the module its stub __init__.pyi names.
__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
