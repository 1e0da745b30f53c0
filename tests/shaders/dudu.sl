/* dudu: Du(x*x) / (2 dx/du) in red and x in green, x = xcomp(P) + 2: equal where the grid's
   differences are exact (for quadratics), whatever the compiler knows of P. */
surface dudu()
{
    float x = xcomp(P) + 2;  /* positive: packed samples hold no negative colours */
    Oi = 1;
    Ci = color(Du(x * x) / (2 * Du(x)), x, 0);
}
