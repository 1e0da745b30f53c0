#pragma once
// The global variables of the shading language: their types, storage, which shader
// classes may read or write them, and where they live in a grid's varying planes.
#include <cstdint>
#include <string>

#include "shader_interface.h"
#include "types.h"

namespace slc {

enum class Global : int {
  P,
  N,
  Ng,
  dPdu,
  dPdv,
  I,
  E,
  u,
  v,
  du,
  dv,
  s,
  t,
  Cs,
  Os,
  Ci,
  Oi,
  L,
  Cl,
  Ol,
  Ps,
  ncomps,
  time,
  dtime,
  dPdtime,
  alpha,
  Ns,  // a light's view of the lit surface's normal (an extension of PRMan and BMRT)
  Count
};
constexpr int kGlobalCount = static_cast<int>(Global::Count);

struct GlobalInfo {
  const char* name;
  Base type;
  bool varying;
  int plane;  // first float plane in the grid's varying block; -1: not stored per point
};

const GlobalInfo& globalInfo(Global g);
int findGlobal(const std::string& name);  // -1 if not a global
bool classReads(ShaderClass c, Global g);
bool classWrites(ShaderClass c, Global g);
// Planes of per-point floats that every grid slot carries (globals that are stored).
int globalPlaneCount();
inline uint32_t globalBit(Global g) { return 1u << static_cast<int>(g); }

}  // namespace slc
