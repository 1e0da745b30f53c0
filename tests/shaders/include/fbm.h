/* fbm.h: fractional Brownian motion and turbulence. */
#ifndef FBM_H
#define FBM_H
#include "patterns.h"

float fbm(point p; float octaves, lacunarity, gain) {
  varying float sum = 0, amp = 1;
  varying point pp = p;
  uniform float i;
  for (i = 0; i < octaves; i += 1) {
    sum += amp * snoise(pp);
    amp *= gain;
    pp *= lacunarity;
  }
  return sum;
}

float turbulence(point p; float octaves) {
  float sum = 0, f = 1, i;
  for (i = 0; i < octaves; i += 1) {
    sum += abs(snoise(p * f)) / f;
    f *= 2;
  }
  return sum;
}
#endif
