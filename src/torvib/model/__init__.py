"""The model and its file: dataclasses in SI, unit strings, model files in and out, checks.

The lowest stage: imports nothing from the rest of torvib but :mod:`torvib.errors`. Its
rooms follow the input pipeline, file -> data -> Model -> validated (:mod:`._load` runs it):

- :mod:`._reading`: a model file, read safely and within limits, to plain data with lines,
  and the readers of that data's values;
- :mod:`._units`: unit strings to SI floats, plausible ranges;
- :mod:`._sections`: one parser per top-level section, assembled by :mod:`._parse`;
- :mod:`._types`: the schema, the frozen dataclasses a :class:`Model` is made of;
- :mod:`._validation`: the checks of a built model by concern, run by :mod:`._validate`;
- :mod:`._parameters`: design parameters by key path, groups, changed values;
- :mod:`._writer`: a model file written again with changed values.

Beside them, what follows from a model (:mod:`._nodes`, :mod:`._geometry`, :mod:`._refs`,
:mod:`._blanks`, :mod:`._discretise`, :mod:`._connectivity`) and what every stage uses
(:mod:`._origin`, :mod:`._frozen`, :mod:`._records`).
"""

import lazy_loader as _lazy

# Each name is imported on first use, from the module its stub __init__.pyi names.
__getattr__, __dir__, __all__ = _lazy.attach_stub(__name__, __file__)
