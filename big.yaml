bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: [1e308,0,0], axis: [1e160,0,0]}]
