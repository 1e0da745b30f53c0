/* stripes: antialiased stripes in s, the filter width from the derivatives. */
#include "include/patterns.h"

surface stripes(float freq = 8, duty = .5; color stripecolor = color(.1, .2, .6))
{
    float ss = repeat(s, freq);
    float fw = filterwidth(s * freq);
    float inside = pulse(0, duty, fw, ss);
    color Ct = mix(Cs, stripecolor, inside);
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Ct * (.2 + .8 * diffuse(Nf));
}
