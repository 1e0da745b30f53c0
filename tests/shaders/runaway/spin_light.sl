/* A light whose loop never ends inside illuminate. */
light spin_light(float intensity = 1) {
    illuminate(point(0, 0, -5)) {
        float k = 0;
        for (k = 0; k < 1; k += 0)
            ;
        Cl = intensity;
    }
}
