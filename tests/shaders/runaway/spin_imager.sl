/* An imager whose loop never ends. */
imager spin_imager() {
    float x = 0;
    while (x == 0)
        x = 0;
}
