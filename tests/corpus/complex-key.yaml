# issue 13: a YAML complex key (TypeError: unhashable type)
name: x
disks:
  ? [a, b]
  : {inertia: 1}
