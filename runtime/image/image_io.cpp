#include "image/image_io.h"

#include <spawn.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

extern char** environ;

namespace slvk::image_io {

namespace {

// The writer process and the renderer's end of its socket.
struct Writer {
  int fd = -1;
  pid_t pid = -1;
  std::string error;  // why it could not start
  ~Writer() {
    if (fd >= 0) ::close(fd);  // end of input: the writer exits
    if (pid > 0) ::waitpid(pid, nullptr, 0);
  }
};

std::mutex mutex;
Writer writer;
bool started = false;

std::string writerPath() {
  const char* env = std::getenv("SLVK_IMAGE_WRITER");
  return env && *env ? env : SLVK_IMAGE_WRITER_PATH;
}

void startLocked() {
  if (started) return;
  started = true;
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
    writer.error = std::string("cannot start the image writer: ") + std::strerror(errno);
    return;
  }
  std::string path = writerPath();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, sv[1], 0);
  posix_spawn_file_actions_adddup2(&fa, sv[1], 1);
  char* argv[] = {const_cast<char*>(path.c_str()), nullptr};
  pid_t pid = -1;
  int rc = posix_spawn(&pid, path.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(sv[1]);
  if (rc != 0) {
    ::close(sv[0]);
    writer.error = "cannot start the image writer '" + path + "': " + std::strerror(rc);
    return;
  }
  writer.fd = sv[0];
  writer.pid = pid;
  // The lowest priority while OpenImageIO loads: it takes the cores only where the
  // frame leaves them idle (at write time, they are).
  ::setpriority(PRIO_PROCESS, static_cast<id_t>(pid), 19);
}

}  // namespace

void preload() {
  std::lock_guard<std::mutex> lock(mutex);
  startLocked();
}

std::string write(const ImageFile& f) {
  std::lock_guard<std::mutex> lock(mutex);
  startLocked();
  if (writer.fd < 0) return writer.error;
  std::string names;
  for (int c = 0; c < f.channels; ++c) names += std::string(f.channelNames[c]) + '\0';
  WriterRequest q;
  q.width = f.width, q.height = f.height, q.channels = f.channels;
  q.x = f.x, q.y = f.y, q.fullWidth = f.fullWidth, q.fullHeight = f.fullHeight;
  q.format = static_cast<int32_t>(f.format);
  q.alphaChannel = f.alphaChannel, q.zChannel = f.zChannel;
  q.pathBytes = static_cast<uint32_t>(std::strlen(f.path));
  q.namesBytes = static_cast<uint32_t>(names.size());
  size_t valueBytes = static_cast<size_t>(f.width) * f.height * f.channels * sizeof(float);
  int32_t status = 1;
  uint32_t len = 0;
  if (!sendAll(writer.fd, &q, sizeof q) || !sendAll(writer.fd, f.path, q.pathBytes) ||
      !sendAll(writer.fd, names.data(), names.size()) ||
      !sendAll(writer.fd, f.values, valueBytes) || !receiveAll(writer.fd, &status, 4) ||
      !receiveAll(writer.fd, &len, 4)) {
    ::close(writer.fd);
    writer.fd = -1;
    writer.error = "the image writer '" + writerPath() + "' stopped; '" + f.path + "' not written";
    return writer.error;
  }
  std::string error(len, '\0');
  if (len > 0 && !receiveAll(writer.fd, error.data(), len)) error = "the image writer stopped";
  return status == 0 ? "" : error;
}

}  // namespace slvk::image_io
