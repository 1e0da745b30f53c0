#include "core/memory.h"

#include <unistd.h>

#include <cstdio>

namespace slvk {

size_t residentBytes() {
  // /proc/self/statm: total and resident pages.
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long total = 0, resident = 0;
  int got = std::fscanf(f, "%lu %lu", &total, &resident);
  std::fclose(f);
  long page = sysconf(_SC_PAGESIZE);
  return got == 2 && page > 0 ? static_cast<size_t>(resident) * static_cast<size_t>(page) : 0;
}

size_t physicalBytes() {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<size_t>(pages) * static_cast<size_t>(page) : 0;
}

}  // namespace slvk
