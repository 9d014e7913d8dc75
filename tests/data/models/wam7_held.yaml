name: the 7R arm of wam7.urdf held at its tool, at the joint values of mechanisms/wam_held.yaml
robot:
  file: wam7.urdf
  q: {j1: 2*atan(1/3), j2: 2*atan(1/2), j3: 2*atan(-1/3), j4: 2*atan(2), j5: 2*atan(1/4),
      j6: 2*atan(-1/2), j7: 2*atan(1/5)}
joints:
  - {name: held, type: fixed, bodies: [tool, base]}
