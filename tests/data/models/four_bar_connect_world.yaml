name: the four-bar of four_bar_connect.xml in world coordinates (two spherical closures)
ground: world
bodies: [world, crank, coupler, rocker]
joints:
  - {name: A, type: R, bodies: [world, crank], point: [0, 0, 0], axis: [0, 1, 0]}
  - {name: B, type: R, bodies: [crank, coupler], point: [0, 0, 1], axis: [0, 1, 0]}
  - {name: D, type: R, bodies: [world, rocker], point: [3, 0, 0], axis: [0, 1, 0]}
  - {name: C_front, type: S, bodies: [coupler, rocker], point: ["3", "0.1", "2"]}
  - {name: C_back, type: S, bodies: [coupler, rocker], point: [3, -0.1, 2]}
