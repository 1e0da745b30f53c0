/* fog: light absorbed and scattered over the distance to the eye (RI spec 3.2,
 * appendix A). */
volume fog(float distance = 1; color background = 0;)
{
    float d = 1 - exp(-length(I) / distance);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}
