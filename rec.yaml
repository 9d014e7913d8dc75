bodies: &x [ground, *x]
