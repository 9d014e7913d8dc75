name: the gripper of gripper_mimic.urdf at q = 0, in world coordinates
ground: palm
bodies: [palm, left_finger, right_finger]
joints:
  - {name: left, type: revolute, bodies: [palm, left_finger], point: [-0.045, 0, 0], axis: [0, 1, 0]}
  - {name: right, type: revolute, bodies: [palm, right_finger], point: [0.045, 0, 0], axis: [0, 1, 0]}
couplings:
  - {name: right mimics left, joints: [right, left], ratio: -1}
