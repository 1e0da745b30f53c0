/* aov_probe: output parameters for the hider to sample (arbitrary output variables):
 * height is the surface's v, base its colour. */
surface aov_probe(output varying float height = 0; output varying color base = 0;)
{
    height = v;
    base = Cs;
    Oi = Os;
    Ci = Os * Cs;
}
