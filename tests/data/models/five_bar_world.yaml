name: the five-bar of five_bar_dh.yaml in world coordinates
bodies: [ground, a_link1, a_link2, b_link1, b_link2]
joints:
  - {name: a_J1, type: R, bodies: [ground, a_link1], point: [0, 0, 0], axis: [0, 0, 1]}
  - {name: a_J2, type: R, bodies: [a_link1, a_link2], point: [0, 1, 0], axis: [0, 0, 1]}
  - {name: b_J1, type: R, bodies: [ground, b_link1], point: [2, 0, 0], axis: [0, 0, 1]}
  - {name: b_J2, type: R, bodies: [b_link1, b_link2], point: [2, 1, 0], axis: [0, 0, 1]}
  - {name: meet, type: R, bodies: [a_link2, b_link2], point: [1, 1, 0], axis: [0, 0, 1]}
