name: the 7R arm of wam7.urdf on a floating base
robot: {file: wam7.urdf, floating_base: true}
