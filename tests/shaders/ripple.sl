/* ripple: concentric ripples displaced along the normal. */
displacement ripple(float amplitude = .02, wavelength = .1; point center = point "shader" (0, 0, 0);)
{
    point Pc = transform("shader", P);
    float d = distance(Pc, center);
    float h = amplitude * sin(2 * PI * d / wavelength);
    P += normalize(N) * h;
    N = calculatenormal(P);
}
