"""Validation: the checks of a built model's values and references, split by concern.

:func:`torvib.validate` (:mod:`torvib.model._validate`) runs them in this order, each
raising the first :class:`~torvib.errors.ModelError` it finds, with its key path:

- :mod:`._layout`: names, materials, stations and every node reference (remembered per
  layout: re-analysis with new values checks only the values);
- :mod:`._parts`: the values of materials, shaft sections, disks, springs and dampers;
- :mod:`._meshes`: gear meshes: teeth, radii, angles, stiffness, matching pitch radii;
- :mod:`._power`: the operating speeds, the power and where it leaves the train;
- :mod:`._settings`: the resonance check's settings, tuning's variables, global damping;
- :mod:`._loads`: the harmonic loads;
- :mod:`._transient`: the transient section, the S-N curves and peak torque ratings.

:mod:`._values` holds the checks of single values they share (and that the stages ask of
their arguments: :func:`~._values.margin_problem`, :func:`~._values.variable_problem`).
"""
