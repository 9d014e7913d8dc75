name: planar_slider.urdf in world coordinates
ground: table
bodies: [table, puck, arm]
joints:
  - {name: slide, type: planar, bodies: [table, puck], point: [0, 0, 0.1], axis: [0, 0, 1]}
  - {name: pivot, type: R, bodies: [puck, arm], point: [0.2, 0, 0.1], axis: [0, 0, 1]}
