"""The section parsers: one module per top-level section of a model file.

Each turns its section of the plain data (:mod:`torvib.model._reading`) into the schema's
dataclasses (:mod:`torvib.model._types`), checking key names, types and unit strings and
reporting every problem with its key path; :func:`torvib.model_from_dict`
(:mod:`torvib.model._parse`) calls them in the file's order. A section parser imports the
shared readers (:mod:`torvib.model._reading._readers`), never another section's parser.

- :mod:`._materials` (``materials``, with each one's ``fatigue``), :mod:`._shafts`,
  :mod:`._disks`, :mod:`._couplings` (``springs`` and ``dampers``), :mod:`._meshes`
  (``gear_meshes``): the train's parts;
- :mod:`._operation`, :mod:`._damping`, :mod:`._loads`: how it runs, dissipates and is
  loaded;
- :mod:`._resonance`, :mod:`._tuning`, :mod:`._groups` (``parameter_groups``),
  :mod:`._discretisation`, :mod:`._transient`: what the analyses are asked.
"""
