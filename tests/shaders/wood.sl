/* wood: rings around the shader-space z axis, wobbled by noise. */
#include "include/fbm.h"

surface
wood(float Ka = 1, Kd = .7, Ks = .3, roughness = .15;
     float ringscale = 12, grainy = 1;
     color lightwood = color(.69, .44, .25), darkwood = color(.35, .22, .08))
{
    point PP = transform("shader", P);
    point PQ = PP + 0.3 * vsnoise(PP * 0.5);
    float r = sqrt(xcomp(PQ) * xcomp(PQ) + ycomp(PQ) * ycomp(PQ)) * ringscale;
    r += abs(snoise(PQ));
    r -= floor(r);
    r = smoothstep(0, 0.8, r) - smoothstep(0.83, 1.0, r);
    color Ct = mix(lightwood, darkwood, r);
    float grain = fbm(PP * vector(1, 1, 40), 3, 2, 0.5);
    Ct *= 1 - 0.2 * grainy * grain;
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Oi = Os;
    Ci = Os * (Ct * (Ka * ambient() + Kd * diffuse(Nf)) + Ks * (1 - r * .5) * specular(Nf, V, roughness));
}
