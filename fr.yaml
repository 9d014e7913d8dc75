bodies: [ground, a]
joints: [{type: R, bodies: [ground, a], point: ["(((2/3)**64)**64)**64",0,0], axis: [1,0,0]}]
