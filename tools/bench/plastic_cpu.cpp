// The best hand-written C++ loop of plastic with point lights that the benchmark
// compares against (built twice: with and without -ffast-math; see CMakeLists.txt).
#include "bench/plastic_cpu.h"

#include <cmath>
#include <cstddef>

namespace {
inline float rsq(float x) { return 1.f / std::sqrt(x); }
}  // namespace

void PLASTIC_CPU_FN(const PlasticSoA& d, size_t begin, size_t end, const BenchLight* lights,
                    int nlights, float Kd, float Ks, float Ka, float invRough, const float amb[3]) {
  const float cosHalfPi = std::cos(3.14159265358979323846f / 2);
  for (size_t i = begin; i < end; ++i) {
    float px = d.P[0][i], py = d.P[1][i], pz = d.P[2][i];
    float nx = d.N[0][i], ny = d.N[1][i], nz = d.N[2][i];
    float nl = rsq(nx * nx + ny * ny + nz * nz);
    nx *= nl, ny *= nl, nz *= nl;
    float s = (px * d.Ng[0][i] + py * d.Ng[1][i] + pz * d.Ng[2][i]) < 0 ? 1.f : -1.f;
    nx *= s, ny *= s, nz *= s;
    float il = rsq(px * px + py * py + pz * pz);
    float vx = -px * il, vy = -py * il, vz = -pz * il;
    float dr = 0, dg = 0, db = 0, sr = 0, sg = 0, sb = 0;
    for (int l = 0; l < nlights; ++l) {
      float lx = lights[l].from[0] - px, ly = lights[l].from[1] - py, lz = lights[l].from[2] - pz;
      float l2 = lx * lx + ly * ly + lz * lz;
      float ll = rsq(l2);
      float ndl = nx * lx + ny * ly + nz * lz;
      if (ndl < cosHalfPi * l2 * ll) continue;
      float att = lights[l].intensity / l2;
      float cr = att * lights[l].color[0], cg = att * lights[l].color[1],
            cb = att * lights[l].color[2];
      float dif = ndl * ll;
      dr += cr * dif, dg += cg * dif, db += cb * dif;
      float hx = lx * ll + vx, hy = ly * ll + vy, hz = lz * ll + vz;
      float hl = rsq(hx * hx + hy * hy + hz * hz);
      float ndh = (nx * hx + ny * hy + nz * hz) * hl;
      float sp = ndh > 0 ? std::pow(ndh, invRough) : 0.f;
      sr += cr * sp, sg += cg * sp, sb += cb * sp;
    }
    float osr = d.Os[0][i], osg = d.Os[1][i], osb = d.Os[2][i];
    d.Ci[0][i] = osr * (d.Cs[0][i] * (Ka * amb[0] + Kd * dr) + Ks * sr);
    d.Ci[1][i] = osg * (d.Cs[1][i] * (Ka * amb[1] + Kd * dg) + Ks * sg);
    d.Ci[2][i] = osb * (d.Cs[2][i] * (Ka * amb[2] + Kd * db) + Ks * sb);
    d.Oi[0][i] = osr, d.Oi[1][i] = osg, d.Oi[2][i] = osb;
  }
}

// The same formula restructured for the compiler's vectoriser: blocks of points,
// lights in the outer loop, no branches (masks instead), so -O3 -march=native turns
// the point loop into AVX lanes (and -ffast-math lets powf vectorise through libmvec).
void PLASTIC_CPU_BLOCKED_FN(const PlasticSoA& d, size_t begin, size_t end, const BenchLight* lights,
                            int nlights, float Kd, float Ks, float Ka, float invRough,
                            const float amb[3]) {
  constexpr size_t kBlock = 256;
  const float cosHalfPi = std::cos(3.14159265358979323846f / 2);
  alignas(32) float nx[kBlock], ny[kBlock], nz[kBlock], vx[kBlock], vy[kBlock], vz[kBlock];
  alignas(32) float dr[kBlock], dg[kBlock], db[kBlock], sr[kBlock], sg[kBlock], sb[kBlock];
  for (size_t b0 = begin; b0 < end; b0 += kBlock) {
    size_t n = end - b0 < kBlock ? end - b0 : kBlock;
    const float *px = d.P[0] + b0, *py = d.P[1] + b0, *pz = d.P[2] + b0;
    for (size_t i = 0; i < n; ++i) {
      float x = d.N[0][b0 + i], y = d.N[1][b0 + i], z = d.N[2][b0 + i];
      float l = 1.f / std::sqrt(x * x + y * y + z * z);
      float s = (px[i] * d.Ng[0][b0 + i] + py[i] * d.Ng[1][b0 + i] + pz[i] * d.Ng[2][b0 + i]) < 0
                    ? l
                    : -l;
      nx[i] = x * s, ny[i] = y * s, nz[i] = z * s;
      float il = 1.f / std::sqrt(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i]);
      vx[i] = -px[i] * il, vy[i] = -py[i] * il, vz[i] = -pz[i] * il;
      dr[i] = dg[i] = db[i] = sr[i] = sg[i] = sb[i] = 0;
    }
    for (int li = 0; li < nlights; ++li) {
      const BenchLight& L = lights[li];
      for (size_t i = 0; i < n; ++i) {
        float lx = L.from[0] - px[i], ly = L.from[1] - py[i], lz = L.from[2] - pz[i];
        float l2 = lx * lx + ly * ly + lz * lz;
        float ll = 1.f / std::sqrt(l2);
        float ndl = nx[i] * lx + ny[i] * ly + nz[i] * lz;
        float lit = ndl >= cosHalfPi * l2 * ll ? 1.f : 0.f;
        float att = lit * L.intensity / l2;
        float dif = ndl * ll * att;
        dr[i] += L.color[0] * dif, dg[i] += L.color[1] * dif, db[i] += L.color[2] * dif;
        float hx = lx * ll + vx[i], hy = ly * ll + vy[i], hz = lz * ll + vz[i];
        float hl = 1.f / std::sqrt(hx * hx + hy * hy + hz * hz);
        float ndh = (nx[i] * hx + ny[i] * hy + nz[i] * hz) * hl;
        float sp = std::pow(ndh > 0 ? ndh : 0.f, invRough) * att;
        sr[i] += L.color[0] * sp, sg[i] += L.color[1] * sp, sb[i] += L.color[2] * sp;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      size_t k = b0 + i;
      float osr = d.Os[0][k], osg = d.Os[1][k], osb = d.Os[2][k];
      d.Ci[0][k] = osr * (d.Cs[0][k] * (Ka * amb[0] + Kd * dr[i]) + Ks * sr[i]);
      d.Ci[1][k] = osg * (d.Cs[1][k] * (Ka * amb[1] + Kd * dg[i]) + Ks * sg[i]);
      d.Ci[2][k] = osb * (d.Cs[2][k] * (Ka * amb[2] + Kd * db[i]) + Ks * sb[i]);
      d.Oi[0][k] = osr, d.Oi[1][k] = osg, d.Oi[2][k] = osb;
    }
  }
}
