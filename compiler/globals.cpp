#include "globals.h"

namespace slc {

namespace {
// Plane layout: triples take three consecutive planes (x, y, z).
const GlobalInfo kGlobals[kGlobalCount] = {
    {"P", Base::Point, true, 0},         {"N", Base::Normal, true, 3},
    {"Ng", Base::Normal, true, 6},       {"dPdu", Base::Vector, true, 9},
    {"dPdv", Base::Vector, true, 12},    {"I", Base::Vector, true, 15},
    {"E", Base::Point, false, -1},       {"u", Base::Float, true, 18},
    {"v", Base::Float, true, 19},        {"du", Base::Float, false, 20},
    {"dv", Base::Float, false, 21},      {"s", Base::Float, true, 22},
    {"t", Base::Float, true, 23},        {"Cs", Base::Color, true, 24},
    {"Os", Base::Color, true, 27},       {"Ci", Base::Color, true, 30},
    {"Oi", Base::Color, true, 33},       {"L", Base::Vector, true, -1},
    {"Cl", Base::Color, true, -1},       {"Ol", Base::Color, true, -1},
    {"Ps", Base::Point, true, -1},       {"ncomps", Base::Float, false, -1},
    {"time", Base::Float, false, -1},    {"dtime", Base::Float, false, -1},
    {"dPdtime", Base::Vector, true, 36}, {"alpha", Base::Float, true, 39},
};
constexpr int kPlaneCount = 40;

uint32_t mask(std::initializer_list<Global> gs) {
  uint32_t m = 0;
  for (Global g : gs) m |= globalBit(g);
  return m;
}
using G = Global;
const uint32_t kCommon = mask({G::ncomps, G::time, G::dtime});
}  // namespace

const GlobalInfo& globalInfo(Global g) { return kGlobals[static_cast<int>(g)]; }

int findGlobal(const std::string& name) {
  for (int i = 0; i < kGlobalCount; ++i)
    if (name == kGlobals[i].name) return i;
  return -1;
}

bool classReads(ShaderClass c, Global g) {
  uint32_t m = 0;
  switch (c) {
    case ShaderClass::Surface:
      m = mask({G::Cs, G::Os, G::P, G::dPdu, G::dPdv,    G::N, G::Ng, G::u,  G::v,  G::du, G::dv,
                G::s,  G::t,  G::I, G::E,    G::dPdtime, G::L, G::Cl, G::Ol, G::Ci, G::Oi});
      break;
    case ShaderClass::Light:
      m = mask({G::P, G::dPdu, G::dPdv, G::N, G::Ng, G::u, G::v, G::du, G::dv, G::s, G::t, G::Ps,
                G::E, G::L, G::Cl, G::Ol});
      break;
    case ShaderClass::Displacement:
      m = mask(
          {G::P, G::dPdu, G::dPdv, G::N, G::Ng, G::I, G::E, G::u, G::v, G::du, G::dv, G::s, G::t});
      break;
    case ShaderClass::Volume:
      m = mask({G::P, G::I, G::E, G::Ci, G::Oi, G::L, G::Cl});
      break;
    case ShaderClass::Imager:
      m = mask({G::P, G::Ci, G::Oi, G::alpha});
      break;
    default:
      m = ~0u;
      break;
  }
  return ((m | kCommon) & globalBit(g)) != 0;
}

bool classWrites(ShaderClass c, Global g) {
  uint32_t m = 0;
  switch (c) {
    case ShaderClass::Surface:
      m = mask({G::Ci, G::Oi, G::N, G::P, G::L, G::Cl});
      break;
    case ShaderClass::Light:
      m = mask({G::Cl, G::Ol, G::L});
      break;
    case ShaderClass::Displacement:
      m = mask({G::P, G::N});
      break;
    case ShaderClass::Volume:
      m = mask({G::Ci, G::Oi});
      break;
    case ShaderClass::Imager:
      m = mask({G::Ci, G::Oi, G::alpha});
      break;
    default:
      m = ~0u;
      break;
  }
  return (m & globalBit(g)) != 0;
}

int globalPlaneCount() { return kPlaneCount; }

}  // namespace slc
