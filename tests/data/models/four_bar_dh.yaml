name: a non-Grashof four-bar from DH chains (ground 2, crank 0.5, coupler 1.2, rocker 0.6)
description: >
  Crank a_J1 at 0: B = (0.5, 0), D = (2, 0), C = (1.61, sqrt(0.2079)) on the branch above the
  ground line. Coupler plus rocker (1.8) is shorter than ground plus crank (2.5): the crank
  cannot turn round; near a_J1 = pi the links are too short to close the loop.
chains:
  - name: a
    rows:
      - {type: R, a: 0.5, alpha: 0, d: 0, q: 0}
      - {type: R, a: 1.2, alpha: 0, d: 0, q: "atan2(sqrt(0.2079), 1.11)"}
  - name: b
    base: {position: [2, 0, 0]}
    rows:
      - {type: R, a: 0.6, alpha: 0, d: 0, q: "atan2(sqrt(0.2079), -0.39)"}
closures:
  - {name: meet, type: R, bodies: [a, b]}
