// Sample keys of the hider: a 64-bit value whose atomicMin keeps the nearest hit.
// Full-float mode: depth bits << 32 | hit id; the winner writes its colour afterwards.
// Packed mode (8-bit output, no output variables): depth bits << 33 | matte << 32 |
// colour in RGB9E5 (9-bit mantissas with a shared exponent, 0 to 65408), one pass.
// Depths are non-negative, so their float bits order like the depths and fit 31 bits.

// Powers of two and floor(log2) through the float bits (no transcendental calls).
float slvk_pow2(int e) { return intBitsToFloat((e + 127) << 23); }

uint slvk_rgb9e5(vec3 c) {
  // NaN (which clamp leaves undefined) packs as 0, infinity as the largest value.
  c = mix(vec3(0.0), min(c, vec3(65408.0)), greaterThan(c, vec3(0.0)));
  float m = max(c.r, max(c.g, c.b));
  int e = max(-16, ((floatBitsToInt(max(m, 1e-30)) >> 23) & 255) - 127) + 16;  // biased
  // 1 / 2^(e - 24), a power of two: multiplying by it gives what dividing by the scale
  // does, without four vector divisions in each of the hider's hits.
  float invScale = slvk_pow2(24 - e);
  if (m * invScale + 0.5 >= 512.0) {
    invScale *= 0.5;
    e += 1;
  }
  uvec3 q = uvec3(min(c * invScale + 0.5, vec3(511.0)));
  return q.r | (q.g << 9) | (q.b << 18) | (uint(e) << 27);
}

vec3 slvk_rgb9e5_decode(uint v) {
  uvec3 q = uvec3(v & 511u, (v >> 9) & 511u, (v >> 18) & 511u);
  return vec3(q) * slvk_pow2(int(v >> 27) - 24);
}

// The key resolve.comp leaves where a sample has fragments but no opaque hit: not empty
// (the filter reads its resolved colour), its high word all ones, as an empty key's (no
// hit's depth has those bits: they would be a NaN), so that it has no depth.
#define SLVK_RESOLVED_KEY (~uint64_t(0) - uint64_t(1))

uint slvk_key_depth(uint64_t key, bool packed) {
  return packed ? uint(key >> 33) : uint(key >> 32);
}
