/* hsvspot: a spotlight whose colour is given in hsv, with a soft barn edge. */
light hsvspot(float intensity = 1, hue = .1, sat = .5;
              point from = point "shader" (0, 0, 0), to = point "shader" (0, 0, 1);
              float coneangle = radians(25), conedeltaangle = radians(8);)
{
    uniform vector A = normalize(to - from);
    uniform color lightcolor = color "hsv" (hue, sat, 1);
    illuminate(from, A, coneangle) {
        float cosangle = L . A / length(L);
        float atten = smoothstep(cos(coneangle), cos(coneangle - conedeltaangle), cosangle);
        Cl = atten * intensity * lightcolor / (L . L);
    }
}
