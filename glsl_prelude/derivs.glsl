// Derivatives over the grid (Du, Dv, Deriv, area, calculatenormal, filterstep): each
// point trades its value with its neighbours through shared memory. Centred
// differences inside the grid, second-order one-sided ones on its edges, so the
// derivatives of quadratics are exact everywhere. Every call holds barriers: the
// compiler only allows these where the whole workgroup runs them together.

shared float slvk_xch[3u * SLVK_GRID_MAX_POINTS];

uint slvk_gi() { return slvk_lp >= slvk_npts ? 0u : slvk_lp % slvk_grid(slvk_rec + SLVK_GRID_NU); }
uint slvk_gj() { return slvk_lp >= slvk_npts ? 0u : slvk_lp / slvk_grid(slvk_rec + SLVK_GRID_NU); }

// d/dk of component c at point k of a line of n points with stride s (in lattice steps),
// in this grid's part of the exchange.
float slvk_diff(uint c, uint k, uint i, uint n, uint s) {
  uint o = c * SLVK_GRID_MAX_POINTS + slvk_xbase;
  if (n < 2u) return 0.0;
  if (n == 2u) return slvk_xch[o + k + (i == 0u ? s : 0u)] - slvk_xch[o + k - (i == 0u ? 0u : s)];
  if (i == 0u) return (-3.0 * slvk_xch[o + k] + 4.0 * slvk_xch[o + k + s] - slvk_xch[o + k + 2u * s]) * 0.5;
  if (i == n - 1u) return (3.0 * slvk_xch[o + k] - 4.0 * slvk_xch[o + k - s] + slvk_xch[o + k - 2u * s]) * 0.5;
  return (slvk_xch[o + k + s] - slvk_xch[o + k - s]) * 0.5;
}

// Writes x to the exchange; returns (d/du, d/dv) per parameter unit for each component.
void slvk_exchange(vec3 x, uint comps, out vec3 ddu, out vec3 ddv) {
  barrier();
  uint l = gl_LocalInvocationID.x;
  slvk_xch[l] = x.x;
  if (comps > 1u) {
    slvk_xch[SLVK_GRID_MAX_POINTS + l] = x.y;
    slvk_xch[2u * SLVK_GRID_MAX_POINTS + l] = x.z;
  }
  barrier();
  uint nu = slvk_grid(slvk_rec + SLVK_GRID_NU), nv = slvk_grid(slvk_rec + SLVK_GRID_NV);
  uint i = slvk_gi(), j = slvk_gj(), k = j * nu + i;
  float du = slvk_load1(SLVK_PLANE_DU), dv = slvk_load1(SLVK_PLANE_DV);
  float su = du != 0.0 ? 1.0 / du : 0.0, sv = dv != 0.0 ? 1.0 / dv : 0.0;
  ddu = vec3(0.0);
  ddv = vec3(0.0);
  for (uint c = 0u; c < comps; ++c) {
    ddu[c] = slvk_diff(c, k, i, nu, 1u) * su;
    ddv[c] = slvk_diff(c, k, j, nv, nu) * sv;
  }
}

float slvk_Du(float x) { vec3 a, b; slvk_exchange(vec3(x), 1u, a, b); return a.x; }
float slvk_Dv(float x) { vec3 a, b; slvk_exchange(vec3(x), 1u, a, b); return b.x; }
vec3 slvk_Du(vec3 x) { vec3 a, b; slvk_exchange(x, 3u, a, b); return a; }
vec3 slvk_Dv(vec3 x) { vec3 a, b; slvk_exchange(x, 3u, a, b); return b; }
// Deriv(num, den) = dnum/du / dden/du + dnum/dv / dden/dv.
float slvk_ratio(float a, float b) { return b != 0.0 ? a / b : 0.0; }
float slvk_Deriv(float num, float den) {
  vec3 nu, nv, du, dv;
  slvk_exchange(vec3(num), 1u, nu, nv);
  slvk_exchange(vec3(den), 1u, du, dv);
  return slvk_ratio(nu.x, du.x) + slvk_ratio(nv.x, dv.x);
}
vec3 slvk_Deriv(vec3 num, float den) {
  vec3 nu, nv, du, dv;
  slvk_exchange(num, 3u, nu, nv);
  slvk_exchange(vec3(den), 1u, du, dv);
  return vec3(slvk_ratio(nu.x, du.x) + slvk_ratio(nv.x, dv.x),
              slvk_ratio(nu.y, du.x) + slvk_ratio(nv.y, dv.x),
              slvk_ratio(nu.z, du.x) + slvk_ratio(nv.z, dv.x));
}
// The surface element of a micropolygon: |Du(p) du x Dv(p) dv|.
float slvk_area(vec3 p) {
  vec3 a, b;
  slvk_exchange(p, 3u, a, b);
  return length(cross(a * slvk_load1(SLVK_PLANE_DU), b * slvk_load1(SLVK_PLANE_DV)));
}
vec3 slvk_calculatenormal(vec3 p) {
  vec3 a, b;
  slvk_exchange(p, 3u, a, b);
  return cross(a, b);
}
// A step from 0 to 1 at edge, box-filtered over the width of x across a micropolygon.
float slvk_filterstep(float edge, float x, float widthScale) {
  vec3 a, b;
  slvk_exchange(vec3(x), 1u, a, b);
  float w = (abs(a.x * slvk_load1(SLVK_PLANE_DU)) + abs(b.x * slvk_load1(SLVK_PLANE_DV))) * widthScale;
  return w > 0.0 ? clamp((x - edge) / w + 0.5, 0.0, 1.0) : step(edge, x);
}
// The box-filtered step over [x0, x1].
float slvk_filterstep(float edge, float x0, float x1, float widthScale) {
  float lo = min(x0, x1), hi = max(x0, x1);
  float m = 0.5 * (lo + hi), w = (hi - lo) * widthScale;
  return w > 0.0 ? clamp((m - edge) / w + 0.5, 0.0, 1.0) : step(edge, m);
}

// Predicated code (varying branches and loops that hold derivatives): a workgroup-wide
// "any lane still active" for loop exits, and selects whose arguments are evaluated
// everywhere (a ?: or && could skip a barrier on some points).
shared uint slvk_anyflag;
bool slvk_any(bool b) {
  barrier();
  if (gl_LocalInvocationID.x == 0u) slvk_anyflag = 0u;
  barrier();
  if (b) atomicOr(slvk_anyflag, 1u);
  barrier();
  return slvk_anyflag != 0u;
}
float slvk_sel(bool c, float a, float b) { return mix(b, a, c); }
vec3 slvk_sel(bool c, vec3 a, vec3 b) { return mix(b, a, bvec3(c)); }
mat4 slvk_sel(bool c, mat4 a, mat4 b) {
  return mat4(mix(b[0], a[0], bvec4(c)), mix(b[1], a[1], bvec4(c)), mix(b[2], a[2], bvec4(c)),
              mix(b[3], a[3], bvec4(c)));
}
uint slvk_sel(bool c, uint a, uint b) { return c ? a : b; }
bool slvk_sel(bool c, bool a, bool b) { return (c && a) || (!c && b); }
bool slvk_and(bool a, bool b) { return a && b; }
bool slvk_or(bool a, bool b) { return a || b; }
