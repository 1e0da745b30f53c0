/* An atmosphere whose loop never ends, under a varying condition. */
volume spin_volume() {
    float x = zcomp(P);
    while (x > -1)
        x = x + 0;
}
