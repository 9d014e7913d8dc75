name: Barrett WAM (7R) held at its end effector, from its standard DH table
source: Barrett WAM standard DH (shared/notes/FIELD.md); joint values of mechanisms/wam_held.yaml
chains:
  - name: wam
    convention: standard
    rows:
      - {type: R, a: 0,      alpha: -pi/2, d: 0,    q: 2*atan(1/3)}
      - {type: R, a: 0,      alpha: pi/2,  d: 0,    q: 2*atan(1/2)}
      - {type: R, a: 0.045,  alpha: -pi/2, d: 0.55, q: 2*atan(-1/3)}
      - {type: R, a: -0.045, alpha: pi/2,  d: 0,    q: 2*atan(2)}
      - {type: R, a: 0,      alpha: -pi/2, d: 0.3,  q: 2*atan(1/4)}
      - {type: R, a: 0,      alpha: pi/2,  d: 0,    q: 2*atan(-1/2)}
      - {type: R, a: 0,      alpha: 0,     d: 0.06, q: 2*atan(1/5)}
hold: [wam]
