name: a three-finger hand (mimic-coupled phalanges) holding a sphere at its fingertips
robot: {file: three_finger_hand.urdf}
bodies:
  - {name: ball, origin: [0, 0, 0.12], shape: {sphere: 0.03}, pose: {position: [0, 0, 0.12]}}
object: ball
contacts:
  - {name: c1, bodies: [dist_1, ball], model: hard_finger, friction: 0.5}
  - {name: c2, bodies: [dist_2, ball], model: hard_finger, friction: 0.5}
  - {name: c3, bodies: [dist_3, ball], model: hard_finger, friction: 0.5}
