# grasp_two_finger_spin.yaml (written by hand, not generated)
#   A unit sphere at p = (0, 0, 0) pinched at c1 = (1, 0, 0) and c2 = (-1, 0, 0) (normals -x and +x,
#   into the sphere) by two fingers of the three-finger design (grasp_three_finger_sphere.yaml):
#   finger k a universal knuckle at B_k = 1.8 u_k - 1.2 z (axes z, w_k = z x u_k) and a revolute
#   middle joint at M_k = 1.8 u_k + 0.2 z about w_k, with u_1 = x, u_2 = -x.
#   By hand: both hard-finger contacts transmit forces through their points only, and every force
#   through c1 and c2 meets the x axis, so the spin about the line through c1 and c2 (the x axis)
#   keeps both contacts with the hand still: N(G^T) = span [0 0 0 1 0 0] (indeterminate), rank G = 5,
#   N(G) = the squeeze along the x axis (graspable); J is 6 x 6 and invertible (neither redundant
#   nor defective). Count: 5 moving bodies (30) - 2 U x 4 - 2 R x 5 - 2 x 3 = 6; J invertible: any
#   object twist keeps the contacts with some joint rates, mobility 6, and one of the 6 is the
#   object's spin alone: the grasp's indeterminate motion, a real motion of the object, so
#   idle 0 (a body held by contacts is never idle: the same answer as with fingertips as ground).
name: Two fingers pinching a sphere (the object can spin)
space: spatial
description: >-
  Two 3-joint fingers pinch a sphere at antipodal points with hard-finger contacts. The sphere can
  spin about the line through the two contacts without any contact moving: the grasp is
  indeterminate, and forward velocity kinematics has a family of answers (any spin about that
  line may be added to the object twist), while inverse kinematics is unique. The squeeze along the
  contact line is the one internal force.
source: >-
  D. Prattichizzo and J. C. Trinkle, "Grasping", Springer Handbook of Robotics, ch. 28 (2008;
  ch. 38 of the 2nd ed., 2016), sec. 28.2.3 (indeterminate grasps, N(G^T)); lecture notes on
  grasping (shared/seed/grasping-notes.md), p. 4 (two point contacts leave "1 dof (not zero)").
bodies:
  - ground
  - prox1
  - dist1
  - prox2
  - dist2
  - {name: sphere, origin: [0, 0, 0], shape: {sphere: 1}}
joints:
  - {name: knuckle1, type: universal, bodies: [ground, prox1], point: [1.8, 0, -1.2], axes: [[0, 0, 1], [0, 1, 0]]}
  - {name: middle1, type: revolute, bodies: [prox1, dist1], point: [1.8, 0, 0.2], axis: [0, 1, 0]}
  - {name: knuckle2, type: universal, bodies: [ground, prox2], point: [-1.8, 0, -1.2], axes: [[0, 0, 1], [0, -1, 0]]}
  - {name: middle2, type: revolute, bodies: [prox2, dist2], point: [-1.8, 0, 0.2], axis: [0, -1, 0]}
contacts:
  - {name: c1, model: hard_finger, bodies: [dist1, sphere], point: [1, 0, 0], normal: [-1, 0, 0], friction: 0.5}
  - {name: c2, model: hard_finger, bodies: [dist2, sphere], point: [-1, 0, 0], normal: [1, 0, 0], friction: 0.5}
object: sphere
expect:
  count: 6
  mobility: 6
  idle: 0
  classes: {redundant: false, indeterminate: true, graspable: true, defective: false}
