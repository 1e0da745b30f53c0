/* nonfinite: infinity (red, where s > 0) and NaN (green) from a shader's arithmetic. */
surface nonfinite(float big = 1e30)
{
    float inf = big * big;
    Ci = color(inf * (s + 0.5), inf - inf, 0.5);
    Oi = 1;
}
