/* rimlight: a light strongest where surfaces turn away from the eye. */
light rimlight(float intensity = 1; color lightcolor = 1; float falloff = 3;
               point from = point "shader" (0, 0, -10);)
{
    illuminate(from) {
        float facing = 1 - abs(normalize(L) . normalize(vector(0, 0, 1)));
        Cl = intensity * lightcolor * pow(facing, falloff);
    }
}
