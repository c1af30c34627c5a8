/* null: no colour, but the surface still hides what is behind it (shadow and depth passes). */
surface null()
{
    Oi = Os;
    Ci = 0;
}
