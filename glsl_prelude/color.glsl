// Colour spaces of RSL colour literals and ctransform: hsv, hsl, xyz (CIE XYZ with
// Rec. 709 primaries and a D65 white), xyY and YIQ (NTSC), to and from rgb.
vec3 slvk_hsv2rgb(vec3 c) {
  float h = fract(c.x) * 6.0, s = c.y, v = c.z;
  vec3 k = clamp(abs(mod(h + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
  return v * mix(vec3(1.0), k, s);
}
vec3 slvk_rgb2hsv(vec3 c) {
  float mx = max(c.r, max(c.g, c.b)), mn = min(c.r, min(c.g, c.b)), d = mx - mn;
  float h = 0.0;
  if (d > 0.0) {
    if (mx == c.r) h = mod((c.g - c.b) / d, 6.0);
    else if (mx == c.g) h = (c.b - c.r) / d + 2.0;
    else h = (c.r - c.g) / d + 4.0;
  }
  return vec3(h / 6.0, mx > 0.0 ? d / mx : 0.0, mx);
}
vec3 slvk_hsl2rgb(vec3 c) {
  float h = fract(c.x) * 6.0, s = c.y, l = c.z;
  vec3 k = clamp(abs(mod(h + vec3(0.0, 4.0, 2.0), 6.0) - 3.0) - 1.0, 0.0, 1.0);
  float chroma = (1.0 - abs(2.0 * l - 1.0)) * s;
  return l + chroma * (k - 0.5);
}
vec3 slvk_rgb2hsl(vec3 c) {
  vec3 hsv = slvk_rgb2hsv(c);
  float mx = hsv.z, mn = min(c.r, min(c.g, c.b)), l = 0.5 * (mx + mn), d = mx - mn;
  float s = d > 0.0 ? d / (1.0 - abs(2.0 * l - 1.0)) : 0.0;
  return vec3(hsv.x, s, l);
}
const mat3 SLVK_XYZ2RGB = mat3(3.2404542, -0.9692660, 0.0556434, -1.5371385, 1.8760108,
                               -0.2040259, -0.4985314, 0.0415560, 1.0572252);
const mat3 SLVK_RGB2XYZ = mat3(0.4124564, 0.2126729, 0.0193339, 0.3575761, 0.7151522,
                               0.1191920, 0.1804375, 0.0721750, 0.9503041);
vec3 slvk_xyz2rgb(vec3 c) { return SLVK_XYZ2RGB * c; }
vec3 slvk_rgb2xyz(vec3 c) { return SLVK_RGB2XYZ * c; }
vec3 slvk_xyY2rgb(vec3 c) {
  float y = c.y != 0.0 ? c.y : 1e-30;
  return slvk_xyz2rgb(vec3(c.x * c.z / y, c.z, (1.0 - c.x - c.y) * c.z / y));
}
vec3 slvk_rgb2xyY(vec3 c) {
  vec3 x = slvk_rgb2xyz(c);
  float sum = x.x + x.y + x.z;
  return sum > 0.0 ? vec3(x.x / sum, x.y / sum, x.y) : vec3(0.0, 0.0, 0.0);
}
const mat3 SLVK_YIQ2RGB = mat3(1.0, 1.0, 1.0, 0.956, -0.272, -1.106, 0.621, -0.647, 1.703);
vec3 slvk_yiq2rgb(vec3 c) { return SLVK_YIQ2RGB * c; }
vec3 slvk_rgb2yiq(vec3 c) { return inverse(SLVK_YIQ2RGB) * c; }
// Colour-space ids are fixed (see compiler/string_table.h): 9 rgb, 10 hsv, 11 hsl,
// 12 xyz, 13 xyY, 14 YIQ, 15 XYZ.
vec3 slvk_to_rgb(uint space, vec3 c) {
  switch (space) {
    case 10u: return slvk_hsv2rgb(c);
    case 11u: return slvk_hsl2rgb(c);
    case 12u: case 15u: return slvk_xyz2rgb(c);
    case 13u: return slvk_xyY2rgb(c);
    case 14u: return slvk_yiq2rgb(c);
    default: return c;
  }
}
vec3 slvk_from_rgb(uint space, vec3 c) {
  switch (space) {
    case 10u: return slvk_rgb2hsv(c);
    case 11u: return slvk_rgb2hsl(c);
    case 12u: case 15u: return slvk_rgb2xyz(c);
    case 13u: return slvk_rgb2xyY(c);
    case 14u: return slvk_rgb2yiq(c);
    default: return c;
  }
}

// Geometry and matrices that GLSL lacks.
vec3 slvk_rotate(vec3 q, float angle, vec3 p0, vec3 p1) {
  vec3 a = normalize(p1 - p0), v = q - p0;
  float c = cos(angle), s = sin(angle);
  return p0 + v * c + cross(a, v) * s + a * dot(a, v) * (1.0 - c);
}
// RSL's matrix functions concatenate like the Ri transform calls: m * T.
mat4 slvk_translate(mat4 m, vec3 t) {
  mat4 r = mat4(1.0);
  r[3] = vec4(t, 1.0);
  return m * r;
}
mat4 slvk_scale(mat4 m, vec3 s) { return m * mat4(vec4(s.x, 0, 0, 0), vec4(0, s.y, 0, 0), vec4(0, 0, s.z, 0), vec4(0, 0, 0, 1)); }
mat4 slvk_rotate(mat4 m, float angle, vec3 axis) {
  vec3 a = normalize(axis);
  float c = cos(angle), s = sin(angle), t = 1.0 - c;
  mat4 r = mat4(vec4(t * a.x * a.x + c, t * a.x * a.y + s * a.z, t * a.x * a.z - s * a.y, 0.0),
                vec4(t * a.x * a.y - s * a.z, t * a.y * a.y + c, t * a.y * a.z + s * a.x, 0.0),
                vec4(t * a.x * a.z + s * a.y, t * a.y * a.z - s * a.x, t * a.z * a.z + c, 0.0),
                vec4(0.0, 0.0, 0.0, 1.0));
  return m * r;
}
// Fresnel reflection and transmission (RI spec 3.2, 15.5): unpolarised, exact.
void slvk_fresnel(vec3 I, vec3 N, float eta, out float Kr, out float Kt, out vec3 R, out vec3 T) {
  vec3 In = normalize(I), Nn = normalize(N);
  float c = -dot(In, Nn);
  if (c < 0.0) {  // from inside
    Nn = -Nn;
    c = -c;
  }
  R = reflect(In, Nn);
  float g2 = 1.0 / (eta * eta) - 1.0 + c * c;  // eta is the ratio of indices, inside/outside
  if (g2 < 0.0) {
    Kr = 1.0;
    Kt = 0.0;
    T = vec3(0.0);
    return;
  }
  float g = sqrt(g2);
  float a = (g - c) / (g + c), b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
  Kr = 0.5 * a * a * (1.0 + b * b);
  Kt = 1.0 - Kr;
  T = refract(In, Nn, eta);
}
vec3 slvk_fresnel_R, slvk_fresnel_T;  // where the 5-argument fresnel() drops R and T
