/* A displacement whose loop never ends before it moves nothing. */
displacement spin_displace() {
    float d = 0;
    while (d >= 0)
        d = abs(d);
    N = calculatenormal(P);
}
