/* Counts the iterations of a loop of n, as grey: n / 100 unless a budget stops it. */
surface count_to(float n = 20) {
    float i = 0, count = 0;
    for (i = 0; i < n; i += 1)
        count += 1;
    Ci = count / 100;
    Oi = 1;
}
