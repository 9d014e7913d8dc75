bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: ["(-8)**0.5",0,0], axis: [1,0,0]}]
