/* dented: a displacement of turbulent dents (after Figure 4 of the 1990 paper). */
displacement dented(float Km = 1; float power = 2.5;)
{
    float size = 1, magnitude = 0, i;
    point P2 = transform("shader", P);
    for (i = 0; i < 6; i += 1) {
        magnitude += abs(.5 - noise(P2 * size)) / size;
        size *= 2;
    }
    magnitude = pow(magnitude, power);
    P -= N * Km * magnitude;
    N = calculatenormal(P);
}
