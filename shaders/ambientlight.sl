/* ambientlight: the same light from everywhere (no illuminate: counted by ambient()). */
light ambientlight(float intensity = 1; color lightcolor = 1;)
{
    Cl = intensity * lightcolor;
}
