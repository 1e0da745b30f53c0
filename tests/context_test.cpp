// The Vulkan context's choices for the driver: lavapipe gets two threads per core
// unless the user set LP_NUM_THREADS (runtime/vk/context.cpp), and the driver makes
// that many (its rasteriser threads are named llvmpipe-N).
#include "vk/context.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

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
  {
    int before = llvmpipeThreads();
    slvk::vk::Context ctx;
    ASSERT_NE(std::getenv("LP_NUM_THREADS"), nullptr);
    EXPECT_EQ(std::string(std::getenv("LP_NUM_THREADS")), std::to_string(2 * cores));
    // (llvmpipe makes at most 16.)
    if (onLavapipe(ctx) && 2 * cores <= 16) {
      EXPECT_EQ(llvmpipeThreads() - before, 2 * cores);
    }
  }
  setenv("LP_NUM_THREADS", "3", 1);
  {
    int before = llvmpipeThreads();
    slvk::vk::Context ctx;
    EXPECT_EQ(std::string(std::getenv("LP_NUM_THREADS")), "3");
    if (onLavapipe(ctx)) {
      EXPECT_EQ(llvmpipeThreads() - before, 3);
    }
  }
}

}  // namespace
