surface f() { float a[1e10]; }
