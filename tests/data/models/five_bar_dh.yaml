name: a planar five-bar from two 2R DH chains closed by a revolute at their tools
chains:
  - name: a
    rows:
      - {type: R, a: 1, alpha: 0, d: 0, q: pi/2}
      - {type: R, a: 1, alpha: 0, d: 0, q: -pi/2}
  - name: b
    base: {position: [2, 0, 0]}
    rows:
      - {type: R, a: 1, alpha: 0, d: 0, q: pi/2}
      - {type: R, a: 1, alpha: 0, d: 0, q: pi/2}
closures:
  - {name: meet, type: R, bodies: [a, b]}
