bodies: [ground, a]
name: 2001-13-45
