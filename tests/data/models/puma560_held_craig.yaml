name: PUMA 560 held at its end effector, from Craig's modified DH table
source: >-
  J. J. Craig, Introduction to Robotics, 3rd ed., Table 3.4 (modified DH), with the parameters of
  Corke & Armstrong-Helouvry 1994 (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318).
chains:
  - name: puma
    convention: modified
    base: {position: [0, 0, 0.6604]}
    rows:
      - {type: R, alpha: 0,     a: 0,      d: 0,       q: 2*atan(1/3)}
      - {type: R, alpha: -pi/2, a: 0,      d: 0,       q: 2*atan(-1/4)}
      - {type: R, alpha: 0,     a: 0.4318, d: 0.15005, q: 2*atan(1/2)}
      - {type: R, alpha: -pi/2, a: 0.0203, d: 0.4318,  q: 2*atan(1/3)}
      - {type: R, alpha: pi/2,  a: 0,      d: 0,       q: 2*atan(-1/2)}
      - {type: R, alpha: -pi/2, a: 0,      d: 0,       q: 2*atan(1/5)}
    tool: {position: [0, 0, 0.0563]}
hold: [puma]
