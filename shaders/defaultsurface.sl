/* defaultsurface: what surfaces without a Surface shader get: the colour, brighter
 * where the surface faces the eye (RI spec 3.2, appendix A). */
surface defaultsurface(float Kd = .8; float Ka = .2;)
{
    float d = normalize(I) . normalize(N);
    Oi = Os;
    Ci = Os * Cs * (Ka + Kd * d * d);
}
