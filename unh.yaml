? [a, b]
: 1
bodies: [ground]
