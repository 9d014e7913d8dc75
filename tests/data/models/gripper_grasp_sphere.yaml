name: the mimic gripper pinching a sphere
robot: {file: gripper_mimic.urdf}
bodies:
  - {name: ball, origin: [0, 0, 0.1], shape: {sphere: 0.04}, pose: {position: [0, 0, 0.1]}}
object: ball
contacts:
  - {name: left_tip, bodies: [left_finger, ball], model: hard_finger, friction: 0.5}
  - {name: right_tip, bodies: [right_finger, ball], model: hard_finger, friction: 0.5}
