/* brick: staggered bricks and mortar from s and t (after the old Companion style). */
#define BRICKWIDTH .25
#define BRICKHEIGHT .08
#define MORTARTHICKNESS .01
#define BMWIDTH (BRICKWIDTH + MORTARTHICKNESS)
#define BMHEIGHT (BRICKHEIGHT + MORTARTHICKNESS)
#define MWF (MORTARTHICKNESS * .5 / BMWIDTH)
#define MHF (MORTARTHICKNESS * .5 / BMHEIGHT)

surface brick(uniform float Ka = 1, Kd = 1;
              uniform color Cbrick = color(.5, .15, .14), Cmortar = color(.5, .5, .5))
{
    color Ct;
    normal Nf;
    float ss, tt, sbrick, tbrick, w, h;
    float scoord = s, tcoord = t;

    ss = scoord / BMWIDTH;
    tt = tcoord / BMHEIGHT;
    if (mod(tt * .5, 1) > .5)
        ss += .5;  /* shift alternate rows */
    sbrick = floor(ss);
    tbrick = floor(tt);
    ss -= sbrick;
    tt -= tbrick;
    w = step(MWF, ss) - step(1 - MWF, ss);
    h = step(MHF, tt) - step(1 - MHF, tt);
    Ct = mix(Cmortar, Cbrick * (0.8 + 0.4 * float cellnoise(sbrick, tbrick)), w * h);
    Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (Ka * ambient() + Kd * diffuse(Nf));
}
