/* toon: banded diffuse light and a dark silhouette. */
surface toon(float bands = 3; color inkcolor = 0; float inkwidth = .3;)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    float lit = 0;
    illuminance(P, Nf, PI / 2) {
        lit += normalize(L) . Nf * (comp(Cl, 0) + comp(Cl, 1) + comp(Cl, 2)) / 3;
    }
    float band = floor(clamp(lit, 0, .999) * bands) / (bands - 1);
    float edge = Nf . V < inkwidth ? 1 : 0;
    Oi = Os;
    Ci = Os * mix(Cs * (.2 + .8 * band), inkcolor, edge);
}
