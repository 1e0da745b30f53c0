/* oldstyle: 1990-era code: point for every direction, implicit float colours. */
surface
oldstyle(float Ka = 1; float Kd = .5; float Ks = .5; float roughness = .1;
         color specularcolor = 1;)
{
    point Nf, V, H;
    color C = 0;

    Nf = faceforward(normalize(N), I);
    V = -normalize(I);
    illuminance(P, Nf, PI / 2) {
        H = normalize(normalize(L) + V);
        C += Cl * (Kd * (Nf . normalize(L)) * Cs + Ks * specularcolor * pow(max(0, Nf . H), 1 / roughness));
    }
    Oi = Os;
    Ci = Os * (C + Ka * ambient() * Cs);
}
