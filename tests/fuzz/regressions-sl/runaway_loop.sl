// A loop that never ends: the VM must stop it at env.loop_limit with a ShaderError.
surface runaway_loop() { float x = 0; while (1) { x += 1; } Ci = color(x); }
