surface f() { float a, b, c, x = 0; for (a = 0; a < 999; a += 1) for (b = 0; b < 999; b += 1) for (c = 0; c < 999; c += 1) x += 1; Ci = color(x); }
