# closure_square_pinwheel.yaml (written by hand, not generated)
#   The square [-1, 1] x [-1, 1], centre (0, 0), four frictionless contacts from a fixture in the
#   C4-symmetric pinwheel: every normal line passes the centre on the same side, so every contact
#   moment m = r x n is +1/2:
#     c1 (1, 1/2)    n = (-1, 0)     c2 (-1/2, 1)  n = (0, -1)
#     c3 (-1, -1/2)  n = (1, 0)      c4 (1/2, -1)  n = (0, 1)
#   By hand: rank(G_n) = 3, but G_n lambda = 0 needs lambda1 = lambda3, lambda2 = lambda4 and then
#   (lambda1 + ... + lambda4)/2 = 0: only lambda = 0, so d* = 0 and no contact is held both ways
#   (closed in 0 of 3 freedoms). The counter-clockwise rotation about the centre gives every
#   contact the normal velocity omega/2 > 0: it opens all four and penetrates none. The grasp,
#   and so the least-norm escape twist, is C4-symmetric, so the escape is that rotation exactly.
name: "Square, four frictionless contacts, pinwheel (not form closed)"
space: planar
description: >-
  The "pinwheel" arrangement of four frictionless contacts on a square: each normal line passes
  the centre on the same side, so all four contact moments have one sign. No set of positive
  contact forces balances, and the square escapes by turning counter-clockwise about its
  centre, which opens all four contacts. Compare closure_square_crossed_couples.yaml, the
  closed four-contact square.
source: >-
  D. Prattichizzo and J. C. Trinkle, "Grasping", Springer Handbook of Robotics, ch. 28 (2008;
  ch. 38 of the 2nd ed., 2016), sec. 28.4 (first-order form closure LP, d* = 0 when no strictly
  positive equilibrium exists); K. M. Lynch and F. C. Park, Modern Robotics, 2017, sec. 12.1.7
  (a twist with G_n^T v >= 0, v != 0, escapes). Verdict and escape derived by hand (header).
bodies:
  - ground
  - {name: square, origin: [0, 0]}
contacts:
  - {name: c1, model: frictionless, bodies: [ground, square], point: [1, 0.5], normal: [-1, 0]}
  - {name: c2, model: frictionless, bodies: [ground, square], point: [-0.5, 1], normal: [0, -1]}
  - {name: c3, model: frictionless, bodies: [ground, square], point: [-1, -0.5], normal: [1, 0]}
  - {name: c4, model: frictionless, bodies: [ground, square], point: [0.5, -1], normal: [0, 1]}
object: square
expect:
  form_closure: false
  frictional_form_closure: false
  force_closure: false
  closure:
    form: {closed: false, rank: 3, margin: 0.0, closed_dim: 0, free_dim: 0}
    escape:
      keeps_contacts: false
      breaks: [c1, c2, c3, c4]
      description: rotation about the axis through the object's centre along z
      screw: {kind: rotation, direction: [0, 0, 1], pitch: 0.0}
