/* mist: exponential fog toward a colour (a volume shader). */
volume mist(float distance = 10; color background = color(.6, .65, .7);)
{
    float d = 1 - exp(-length(I) / distance);
    Ci = mix(Ci, background, d);
    Oi = mix(Oi, color(1, 1, 1), d);
}
