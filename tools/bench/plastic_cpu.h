#pragma once
// The hand-written C++ plastic loop the benchmark compares the compiled kernel with.
#include <cstddef>

struct PlasticSoA {
  float* P[3];
  float* N[3];
  float* Ng[3];
  float* Cs[3];
  float* Os[3];
  float* Ci[3];
  float* Oi[3];
};
struct BenchLight {
  float from[3];
  float color[3];
  float intensity;
};
using PlasticCpuFn = void (*)(const PlasticSoA&, size_t, size_t, const BenchLight*, int, float,
                              float, float, float, const float*);
void plasticCpu(const PlasticSoA&, size_t, size_t, const BenchLight*, int, float, float, float,
                float, const float*);
void plasticCpuFast(const PlasticSoA&, size_t, size_t, const BenchLight*, int, float, float, float,
                    float, const float*);
void plasticCpuBlocked(const PlasticSoA&, size_t, size_t, const BenchLight*, int, float, float,
                       float, float, const float*);
void plasticCpuBlockedFast(const PlasticSoA&, size_t, size_t, const BenchLight*, int, float, float,
                           float, float, const float*);
