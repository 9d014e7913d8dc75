name: the mimic gripper pinching a mesh cube (meshes/cube8cm.stl, 0.08 wide, turned 45 degrees about x)
robot: {file: gripper_mimic.urdf}
bodies:
  - {name: cube, origin: [0, 0, 0.1], shape: {mesh: meshes/cube8cm.stl},
     pose: {position: [0, 0, 0.1], rpy: [0.7853981633974483, 0, 0]}}
object: cube
contacts:
  - {name: left_pad, bodies: [left_finger, cube], model: hard_finger, friction: 0.5}
  - {name: right_pad, bodies: [right_finger, cube], model: hard_finger, friction: 0.5}
