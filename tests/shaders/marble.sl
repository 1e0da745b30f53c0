/* marble: veins from turbulence through a colour spline. */
#include "include/fbm.h"

surface marble(float Ka = 1, Kd = .6, Ks = .4, roughness = .1, veinfreq = 2;
               color veincolor = color(.15, .1, .25))
{
    point PP = transform("shader", P) * veinfreq;
    float t = turbulence(PP, 6);
    float x = sin(xcomp(PP) * 2 + 3 * t) * 0.5 + 0.5;
    color Ct = color spline(x, color(.9, .9, .85), color(.9, .9, .85), color(.75, .72, .7),
                            veincolor, color(.8, .8, .75), color(.9, .9, .85), color(.9, .9, .85));
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * specular(Nf, -normalize(I), roughness));
}
