name: gripper_linkage.xml in world coordinates
ground: world
bodies: [world, l_crank, l_coupler, l_rocker, r_crank, r_coupler, r_rocker]
joints:
  - {name: l_drive, type: R, bodies: [world, l_crank], point: [0, 0, 0], axis: [0, 1, 0]}
  - {name: l_B, type: R, bodies: [l_crank, l_coupler], point: [0, 0, 1], axis: [0, 1, 0]}
  - {name: l_D, type: R, bodies: [world, l_rocker], point: [-3, 0, 0], axis: [0, 1, 0]}
  - {name: r_drive, type: R, bodies: [world, r_crank], point: [1, 0, 0], axis: [0, 1, 0]}
  - {name: r_B, type: R, bodies: [r_crank, r_coupler], point: [1, 0, 1], axis: [0, 1, 0]}
  - {name: r_D, type: R, bodies: [world, r_rocker], point: [4, 0, 0], axis: [0, 1, 0]}
  - {name: l_close, type: S, bodies: [l_coupler, l_rocker], point: [-3, 0, 2]}
  - {name: r_close, type: S, bodies: [r_coupler, r_rocker], point: [4, 0, 2]}
couplings:
  - {name: tie, joints: [r_drive, l_drive], ratio: -1}
