name: the mimic gripper holding a box between its pads
robot: {file: gripper_mimic.urdf, q: {left: 0}}
bodies:
  - {name: box, origin: [0, 0, 0.1], shape: {box: [0.08, 0.04, 0.06]}, pose: {position: [0, 0, 0.1]}}
object: box
contacts:
  - {name: left_pad, bodies: [left_finger, box], model: soft_finger, friction: 0.5, torsion: 0.1}
  - {name: right_pad, bodies: [right_finger, box], model: soft_finger, friction: 0.5, torsion: 0.1}
