"""Reading: a model file to plain data, and the readers of that data's values.

The first room of the input pipeline (file -> data -> Model -> validated). Its modules:

- :mod:`._safe_io`: a model file's text, after checks of suffix, kind and size (and any
  file written atomically, replacing a file or only taking a free name);
- :mod:`._held`: the edges of such a write, which a stop signal does not cut;
- :mod:`._files`: YAML, TOML or JSON text to nested dicts and lists;
- :mod:`._lines`: those dicts and lists with the line of every entry, for messages;
- :mod:`._limits`: the bounds of every input (size, depth, number ranges), checked before
  any work;
- :mod:`._readers`: a value of the data read with its key path (a mapping, its keys, a
  quantity with its unit, a name, node references...), shared by every section parser.

Each module is imported by its own path: the light ones (:mod:`._safe_io`) load alone.
"""
