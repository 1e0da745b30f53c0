#include "globals.h"

#include "slvk_abi.h"

namespace slc {

namespace {
// Planes come from the ABI (slvk_abi.h); -1: not stored per point.
using namespace slvk::abi;
const GlobalInfo kGlobals[kGlobalCount] = {
    {"P", Base::Point, true, kPlaneP},
    {"N", Base::Normal, true, kPlaneN},
    {"Ng", Base::Normal, true, kPlaneNg},
    {"dPdu", Base::Vector, true, kPlaneDPdu},
    {"dPdv", Base::Vector, true, kPlaneDPdv},
    {"I", Base::Vector, true, kPlaneI},
    {"E", Base::Point, false, -1},
    {"u", Base::Float, true, kPlaneU},
    {"v", Base::Float, true, kPlaneV},
    {"du", Base::Float, false, kPlaneDu},
    {"dv", Base::Float, false, kPlaneDv},
    {"s", Base::Float, true, kPlaneS},
    {"t", Base::Float, true, kPlaneT},
    {"Cs", Base::Color, true, kPlaneCs},
    {"Os", Base::Color, true, kPlaneOs},
    {"Ci", Base::Color, true, kPlaneCi},
    {"Oi", Base::Color, true, kPlaneOi},
    {"L", Base::Vector, true, -1},
    {"Cl", Base::Color, true, -1},
    {"Ol", Base::Color, true, -1},
    {"Ps", Base::Point, true, -1},
    {"ncomps", Base::Float, false, -1},
    {"time", Base::Float, false, -1},
    {"dtime", Base::Float, false, -1},
    {"dPdtime", Base::Vector, true, kPlaneDPdtime},
    {"alpha", Base::Float, true, kPlaneAlpha},
    {"Ns", Base::Normal, true, -1},
};
constexpr int kPlaneCount = kGlobalPlanes;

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
