/* defaultsurface: what a primitive gets without a Surface; lit from the eye, no lights needed. */
surface defaultsurface(float Kd = .8; float Ka = .2;)
{
    float d = normalize(I) . normalize(N);
    Oi = Os;
    Ci = Os * Cs * (Ka + Kd * d * d);
}
