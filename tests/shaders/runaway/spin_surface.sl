/* A surface whose loop never ends (its condition never changes), then lit colour. */
surface spin_surface(float limit = 1) {
    float x = 0;
    while (x < limit)
        x = x * 1;
    Ci = 0;
    illuminance(P)
        Ci += Cl * Cs;
    Oi = 1;
}
