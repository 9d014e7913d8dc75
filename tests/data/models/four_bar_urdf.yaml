name: four-bar from a URDF tree closed by a revolute at C
robot: {file: four_bar_open.urdf}
joints:
  - {name: C, type: revolute, bodies: [coupler, rocker], point: [3, 0, 2], axis: [0, 1, 0]}
