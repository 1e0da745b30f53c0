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
