surface f() { color b[900000000]; b[0] = 1; }
