# issue 13: a 6-level alias bomb as the name (a 4.3 MB message)
x: &a0 [lol]
y: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]
z: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]
u: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]
v: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]
w: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]
q: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]
name: *a6
