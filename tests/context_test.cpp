// The Vulkan context's choices for the driver (runtime/vk/context.cpp): lavapipe gets
// two threads per core unless the user set LP_NUM_THREADS, and the driver makes that
// many (its rasteriser threads are named llvmpipe-N); its compute threads flush
// denormal floats to zero, and the host's thread keeps them.
#include "vk/context.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "globals.h"
#include "shade/kernel_runner.h"
#include "test_util.h"

namespace {

// This process's threads whose names start with llvmpipe-.
int llvmpipeThreads() {
  int n = 0;
  for (const auto& t : std::filesystem::directory_iterator("/proc/self/task")) {
    std::ifstream comm(t.path() / "comm");
    std::string name;
    std::getline(comm, name);
    n += name.rfind("llvmpipe-", 0) == 0;
  }
  return n;
}

// llvmpipeThreads() once it is `expected`, or after 5 s: a new thread takes its name
// only once it runs, and a context's threads leave /proc/self/task a little after the
// context goes.
int settledThreads(int expected) {
  for (int i = 0; i < 500 && llvmpipeThreads() != expected; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return llvmpipeThreads();
}

// Restores LP_NUM_THREADS as the test found it.
struct SavedThreads {
  std::string value;
  bool had = false;
  SavedThreads() {
    if (const char* v = std::getenv("LP_NUM_THREADS")) value = v, had = true;
  }
  ~SavedThreads() {
    if (had)
      setenv("LP_NUM_THREADS", value.c_str(), 1);
    else
      unsetenv("LP_NUM_THREADS");
  }
};

bool onLavapipe(const slvk::vk::Context& ctx) {
  return ctx.deviceName().find("llvmpipe") != std::string::npos;
}

TEST(Context, LavapipeGetsTwoThreadsPerCoreUnlessTheUserChose) {
  SavedThreads saved;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  unsetenv("LP_NUM_THREADS");
  const int baseline = llvmpipeThreads();
  {
    int before = baseline;
    slvk::vk::Context ctx;
    ASSERT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
    EXPECT_EQ(std::string(std::getenv("LP_NUM_THREADS")), std::to_string(2 * cores));
    // (llvmpipe makes at most 16.)
    if (onLavapipe(ctx) && 2 * cores <= 16) {
      EXPECT_EQ(settledThreads(before + 2 * cores) - before, 2 * cores);
    }
  }
  setenv("LP_NUM_THREADS", "3", 1);
  {
    int before = settledThreads(baseline);
    slvk::vk::Context ctx;
    EXPECT_EQ(std::string(std::getenv("LP_NUM_THREADS")), "3");
    if (onLavapipe(ctx)) {
      EXPECT_EQ(settledThreads(before + 3) - before, 3);
    }
  }
}

TEST(Context, KernelsFlushDenormalsAndTheHostKeepsThem) {
#if defined(__x86_64__) || defined(__i386__)
  slc::StringTable st;
  auto r = slc::compileSource("denormal.sl", "surface d() { Ci = color(u * 1e-10, u, 0); Oi = 1; }",
                              {}, st);
  ASSERT_TRUE(r.interface) << r.diagnostics;
  slvk::KernelRunner k(slvk::test::context(), st, *r.interface, {}, 1);
  float* u = k.plane(slc::globalInfo(slc::Global::u).plane);
  for (uint32_t i = 0; i < k.points(); ++i) u[i] = 1e-30f;
  k.run();
  const float* ci = k.plane(slc::globalInfo(slc::Global::Ci).plane);
  EXPECT_EQ(ci[0], 0.f) << "1e-30 * 1e-10 is a denormal, which the kernels flush";
  EXPECT_EQ(ci[k.points()], 1e-30f);  // (green: u itself, a normal float)
  volatile float a = 1e-30f, b = 1e-10f;
  EXPECT_GT(a * b, 0.f) << "the host's thread keeps denormals";
#else
  GTEST_SKIP() << "denormal flushing is set on x86 only";
#endif
}

}  // namespace
