# issue 13: a recursive YAML alias
name: x
shafts: &s {a: *s}
