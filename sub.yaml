bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: [0,0,0], axis: [1e-320,0,0]}]
