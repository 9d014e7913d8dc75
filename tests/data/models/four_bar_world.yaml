name: the same four-bar in world coordinates
ground: base
bodies: [base, crank, coupler, rocker]
joints:
  - {name: A, type: R, bodies: [base, crank], point: [0, 0, 0], axis: [0, 1, 0]}
  - {name: B, type: R, bodies: [crank, coupler], point: [0, 0, 1], axis: [0, 1, 0]}
  - {name: D, type: R, bodies: [base, rocker], point: [3, 0, 0], axis: [0, 1, 0]}
  - {name: C, type: R, bodies: [coupler, rocker], point: [3, 0, 2], axis: [0, 1, 0]}
