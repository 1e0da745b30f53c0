#pragma once
// The process's memory as the kernel counts it, for the guard that stops a scene
// before it takes the machine (Option "limits" "memory").
#include <cstddef>
#include <vector>

namespace slvk {

// Resident memory of this process now, in bytes (0 where it cannot be read).
size_t residentBytes();
// The machine's physical memory, in bytes (0 where it cannot be read).
size_t physicalBytes();

// Asks the kernel for transparent huge pages over the 2 MiB pages inside [p, p + bytes),
// before anything touches them. On this project's machines a first touch of a 4 KiB page
// costs about 2 ns a byte (a fault each), of a huge page about 0.06: a fresh frame's
// buffers and images would fault longer than the renderer fills them.
void adviseHugePages(void* p, size_t bytes);

// Starts this process again, at once, with glibc's malloc advising its heap and its
// mapped chunks for huge pages (the tunable glibc.malloc.hugetlb, which glibc reads only
// when a process starts): the allocations of a frame, of a scene read from a file and
// of lavapipe's device memory then fault once per 2 MiB, not per 4 KiB. Call it first
// in main; it returns at once in the process started again (which gives GLIBC_TUNABLES
// back as it was, for the processes it starts), where GLIBC_TUNABLES already names the
// tunable, or when the process cannot start itself again.
void restartWithHugePageHeap(char** argv);

// Room for n elements in v; memory it takes fresh is advised for huge pages. What v held
// is kept only when it had the room already.
template <class T>
void reserveFresh(std::vector<T>& v, size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T>().swap(v);
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
}

// v.assign(n, value) over memory advised for huge pages.
template <class T>
void assignFresh(std::vector<T>& v, size_t n, const T& value) {
  reserveFresh(v, n);
  v.assign(n, value);
}

}  // namespace slvk
