#include "image/image_io.h"

#include <dlfcn.h>

#include <cstdlib>
#include <future>
#include <mutex>

namespace slvk::image_io {

namespace {

struct Plugin {
  SlvkWriteImageFn write = nullptr;
  std::string error;  // why it did not load
};

Plugin load() {
  Plugin p;
  const char* env = std::getenv("SLVK_IMAGE_IO");
  std::string path = env && *env ? env : SLVK_IMAGE_IO_PLUGIN;
  // RTLD_NOW: every relocation now, on the loading thread, not at the first write.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    p.error = "cannot load the image I/O plugin '" + path + "': " + (e ? e : "unknown error");
    return p;
  }
  p.write = reinterpret_cast<SlvkWriteImageFn>(dlsym(handle, "slvk_write_image"));
  if (!p.write) p.error = "the image I/O plugin '" + path + "' has no slvk_write_image";
  return p;  // the plugin stays loaded for the process's life
}

std::mutex mutex;
std::shared_future<Plugin> plugin;

std::shared_future<Plugin> start(std::launch how) {
  std::lock_guard<std::mutex> lock(mutex);
  if (!plugin.valid()) plugin = std::async(how, load).share();
  return plugin;
}

}  // namespace

void preload() { start(std::launch::async); }

std::string write(const SlvkImageFile& file) {
  const Plugin& p = start(std::launch::deferred).get();
  if (!p.write) return p.error;
  char error[1024] = "";
  return p.write(&file, error, sizeof error) == 0 ? "" : std::string(error);
}

}  // namespace slvk::image_io
