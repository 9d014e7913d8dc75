# closure_cylinder_seven_contacts.yaml (written by hand, not generated)
#   A cylinder of radius 1 and length 2 along z, centre (0, 0, 0), seven frictionless contacts
#   from a fixture (n into the cylinder, moment m = r x n):
#     top (z = 1, n = -z):      c1 (1/2, 0, 1)  m = (0, 1/2, 0);   c2 (-1/2, 0, 1)  m = (0, -1/2, 0)
#     bottom (z = -1, n = +z):  c3 (0, 1/2, -1) m = (1/2, 0, 0);   c4 (0, -1/2, -1) m = (-1/2, 0, 0)
#     side (n = -r, through the axis, m = 0): c5 (1, 0, 0), c6 (-3/5, 4/5, 0), c7 (-3/5, -4/5, 0)
#   By hand: the end contacts span (f_z, m_x, m_y), the side contacts (f_x, f_y), nothing gives
#   m_z: rank G_n = 5. N(G_n) = {ends all e, sides (6k/5, k, k)}: strictly positive, so the
#   grasp is form closed modulo its one free motion, closed in 5 of 6 freedoms, with d* = the best
#   min(e, k) under 4e + 16k/5 <= 7: e = k = 35/36. The rotation about the cylinder's axis moves
#   every contact point along the surface: N(G_n^T) = span [0 0 0 0 0 1], it keeps every contact.
name: "Cylinder, seven frictionless contacts (closed in 5 of 6 freedoms)"
space: spatial
description: >-
  The lecture notes' exercise: someone claims a form closure grasp of a cylinder with seven
  contacts. Seven frictionless contacts (two on each end face, three on the side) block every
  motion but one: the contact normals of a body of revolution never resist the rotation about
  its axis, which keeps every contact. Not form closed, but form closed in 5 of 6 freedoms
  (modulo the spin, which the geometry does not see).
source: >-
  Lecture notes on grasping (shared/seed/grasping-notes.md), exercise 2 ("form closure grasp of
  a cylinder using 7 contacts": "you can form close 5 dof (excluding rotation about the
  cylinder's axis)"); X. Markenscoff, L. Ni and C. H. Papadimitriou, "The geometry of grasping",
  IJRR 9(1), 1990 (bodies of revolution cannot be form closed); D. Prattichizzo and J. C.
  Trinkle, "Grasping", Springer Handbook of Robotics, ch. 28 (2008; ch. 38 of the 2nd ed.,
  2016), sec. 28.4 (rank test). Rank, certificate and escape derived by hand (header).
bodies:
  - ground
  - {name: cylinder, origin: [0, 0, 0], shape: {cylinder: {radius: 1, length: 2}}}
contacts:
  - {name: c1, model: frictionless, bodies: [ground, cylinder], point: [0.5, 0, 1], normal: [0, 0, -1]}
  - {name: c2, model: frictionless, bodies: [ground, cylinder], point: [-0.5, 0, 1], normal: [0, 0, -1]}
  - {name: c3, model: frictionless, bodies: [ground, cylinder], point: [0, 0.5, -1], normal: [0, 0, 1]}
  - {name: c4, model: frictionless, bodies: [ground, cylinder], point: [0, -0.5, -1], normal: [0, 0, 1]}
  - {name: c5, model: frictionless, bodies: [ground, cylinder], point: [1, 0, 0], normal: [-1, 0, 0]}
  - {name: c6, model: frictionless, bodies: [ground, cylinder], point: [-0.6, 0.8, 0], normal: [0.6, -0.8, 0]}
  - {name: c7, model: frictionless, bodies: [ground, cylinder], point: [-0.6, -0.8, 0], normal: [0.6, 0.8, 0]}
object: cylinder
expect:
  form_closure: false
  frictional_form_closure: false
  closure:
    form: {closed: false, rank: 5, margin: 0.9722222222222222, closed_dim: 5, free_dim: 1}
    escape:
      keeps_contacts: true
      breaks: []
      description: rotation about the axis through the object's centre along z
      screw: {kind: rotation, point: [0, 0, 0], direction: [0, 0, 1], pitch: 0.0}
