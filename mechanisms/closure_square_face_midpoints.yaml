# closure_square_face_midpoints.yaml (written by hand, not generated)
#   The square [-1, 1] x [-1, 1], centre (0, 0), four frictionless contacts from a fixture at the
#   face midpoints (1, 0), (0, 1), (-1, 0), (0, -1), normals into the square: every normal line
#   passes through the centre, so every contact moment is 0.
#   By hand: G_n = [[-1, 0, 1, 0], [0, -1, 0, 1], [0, 0, 0, 0]] has rank 2 < 3; lambda = 1 balances
#   (d* = 1: the LP alone would pass it), and both pairs are held along their lines (closed in 2
#   of 3 freedoms). The rotation about the centre moves every contact point along its face: it
#   keeps all four contacts, N(G_n^T) = span [0, 0, 1].
name: "Square, four frictionless contacts at the face midpoints (not form closed)"
space: planar
description: >-
  Four frictionless contacts at the midpoints of a square's faces. The forces balance and both
  translations are blocked, but every normal passes through the centre, so nothing resists a
  rotation about the centre: it keeps every contact. The rank test of form closure fails while
  the LP alone would pass.
source: >-
  D. Prattichizzo and J. C. Trinkle, "Grasping", Springer Handbook of Robotics, ch. 28 (2008;
  ch. 38 of the 2nd ed., 2016), sec. 28.4 (form closure needs rank(G_n) = d as well as the LP);
  shared/notes/FIELD.md (the LP must be paired with the rank test: concurrent normals give
  d* = 1 with a free rotation). Verdict and escape derived by hand (header).
bodies:
  - ground
  - {name: square, origin: [0, 0]}
contacts:
  - {name: c1, model: frictionless, bodies: [ground, square], point: [1, 0], normal: [-1, 0]}
  - {name: c2, model: frictionless, bodies: [ground, square], point: [0, 1], normal: [0, -1]}
  - {name: c3, model: frictionless, bodies: [ground, square], point: [-1, 0], normal: [1, 0]}
  - {name: c4, model: frictionless, bodies: [ground, square], point: [0, -1], normal: [0, 1]}
object: square
expect:
  form_closure: false
  frictional_form_closure: false
  force_closure: false
  closure:
    form: {closed: false, rank: 2, margin: 1.0, closed_dim: 2, free_dim: 1}
    escape:
      keeps_contacts: true
      breaks: []
      description: rotation about the axis through the object's centre along z
      screw: {kind: rotation, point: [0, 0, 0], direction: [0, 0, 1], pitch: 0.0}
