/* patterns.h: pattern-making macros in the style of 1990s shader libraries. */
#ifndef PATTERNS_H
#define PATTERNS_H

#define MINFILTWIDTH 1.0e-6
#define filterwidth(x) max(abs(Du(x) * du) + abs(Dv(x) * dv), MINFILTWIDTH)
#define boxstep(a, b, x) clamp(((x) - (a)) / ((b) - (a)), 0, 1)
#define pulse(a, b, fuzz, x) \
  (smoothstep((a) - (fuzz), (a), (x)) - smoothstep((b) - (fuzz), (b), (x)))
#define repeat(x, freq) (mod((x) * (freq), 1.0))
#define snoise(p) (2 * noise(p) - 1)
#define vsnoise(p) (2 * (vector noise(p)) - 1)
#define LUMINANCE(c) (0.299 * comp(c, 0) + 0.587 * comp(c, 1) + 0.114 * comp(c, 2))

#endif
