/* checker: a checkerboard in (s, t), filtered with filterstep. */
surface checker(float Kd = .8, frequency = 4; color blackcolor = 0;)
{
    float smod = mod(s * frequency, 1), tmod = mod(t * frequency, 1);
    float x = filterstep(.5, smod), y = filterstep(.5, tmod);
    float check = x * (1 - y) + y * (1 - x);
    color Ct = mix(Cs, blackcolor, check);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Kd * diffuse(Nf) + .1 * ambient());
}
