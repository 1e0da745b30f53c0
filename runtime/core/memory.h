#pragma once
// The process's memory as the kernel counts it, for the guard that stops a scene
// before it takes the machine (Option "limits" "memory").
#include <cstddef>

namespace slvk {

// Resident memory of this process now, in bytes (0 where it cannot be read).
size_t residentBytes();
// The machine's physical memory, in bytes (0 where it cannot be read).
size_t physicalBytes();

}  // namespace slvk
