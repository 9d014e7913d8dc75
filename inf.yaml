bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: ["1e999",0,0], axis: [1,0,0]}]
