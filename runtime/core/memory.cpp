#include "core/memory.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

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

void adviseHugePages(void* p, size_t bytes) {
  constexpr uintptr_t huge = uintptr_t(2) << 20;
  auto start = (reinterpret_cast<uintptr_t>(p) + huge - 1) & ~(huge - 1);
  auto end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(huge - 1);
  // Advice only: where the kernel has no huge pages, the memory is as it was.
  if (end > start) madvise(reinterpret_cast<void*>(start), end - start, MADV_HUGEPAGE);
}

void restartWithHugePageHeap(char** argv) {
  // The marker holds what GLIBC_TUNABLES was: "-" when unset, else "=" and its value.
  const char* kMarker = "SLVK_HEAP_TUNABLES";
  const char* kTunable = "glibc.malloc.hugetlb=1";
  auto giveBack = [&](const char* was) {
    if (was[0] == '=')
      setenv("GLIBC_TUNABLES", was + 1, 1);
    else
      unsetenv("GLIBC_TUNABLES");
    unsetenv(kMarker);
  };
  if (const char* was = std::getenv(kMarker)) {
    std::string copy = was;
    giveBack(copy.c_str());
    return;
  }
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (!argv || !argv[0] || (tunables && std::strstr(tunables, "glibc.malloc.hugetlb"))) return;
  std::string was = tunables ? std::string("=") + tunables : "-";
  std::string asked = tunables && *tunables ? std::string(tunables) + ":" + kTunable : kTunable;
  setenv(kMarker, was.c_str(), 1);
  setenv("GLIBC_TUNABLES", asked.c_str(), 1);
  execv("/proc/self/exe", argv);
  giveBack(was.c_str());  // (it could not: on as it is)
}

size_t physicalBytes() {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<size_t>(pages) * static_cast<size_t>(page) : 0;
}

}  // namespace slvk
