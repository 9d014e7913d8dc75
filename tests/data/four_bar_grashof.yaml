name: planar four-bar, crank at 180°, lengths as parameters
description: >
  Ground A–D of length g on the x axis, crank A–B of length a turned to 180°
  (B at (−a, 0)), coupler B–C of length b, rocker C–D of length c; C is where the
  circles about B (radius b) and D (radius c) meet, elbow up. With a the shortest
  and g the longest link the crank reaches 180° exactly when a + g ≤ b + c
  (Grashof, s + l ≤ p + q): beyond, C does not exist (the square root of a
  negative number) and at equality the four joints lie on one line.
source: Grashof's criterion, e.g. Norton, Design of Machinery, sec. 2.12.
params:
  a: 1
  b: 2.5
  c: 2
  g: 3
  d: g + a                          # |BD|
  x: (b**2 - c**2 + d**2) / (2*d)   # C along BD from B
  h: sqrt(b**2 - x**2)              # C off the line
space: planar
bodies: [ground, crank, coupler, rocker]
joints:
  - {name: A, type: R, bodies: [ground, crank], point: [0, 0]}
  - {name: B, type: R, bodies: [crank, coupler], point: [-a, 0]}
  - {name: C, type: R, bodies: [coupler, rocker], point: [-a + x, h]}
  - {name: D, type: R, bodies: [rocker, ground], point: [g, 0]}
expect: {count: 1, mobility: 1}
