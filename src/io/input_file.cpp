#include "flatflight/io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "flatflight/core/errors.h"
#include "yaml_reader.h"

namespace flatflight::io {
namespace {

const char* kind_of(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string mib(std::size_t bytes) {
  return bytes % (1u << 20) == 0 ? std::to_string(bytes >> 20) + " MiB"
                                 : std::to_string(bytes) + " bytes";
}

}  // namespace

std::string read_input_file(const std::string& path, const std::string& what,
                            std::size_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    fail(what, path, std::string("cannot be read: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    fail(what, path, std::string("is ") + kind_of(st.st_mode) + ", not a regular file");
  if (static_cast<std::size_t>(st.st_size) > max_bytes)
    fail(what, path,
         std::to_string(st.st_size) + " bytes; a file here may have at most " + mib(max_bytes));
  // O_NONBLOCK: a file swapped for a FIFO between the stat and the open cannot block the open;
  // fstat then checks what was opened.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(what, path, std::string("cannot be read: ") + std::strerror(errno));
  struct stat opened {};
  if (::fstat(fd, &opened) != 0 || !S_ISREG(opened.st_mode)) {
    ::close(fd);
    fail(what, path, "is not a regular file");
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(opened.st_size));
  char chunk[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, chunk, sizeof chunk);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const int e = errno;
      ::close(fd);
      fail(what, path, std::string("cannot be read: ") + std::strerror(e));
    }
    if (r == 0) break;
    text.append(chunk, static_cast<std::size_t>(r));
    if (text.size() > max_bytes) {
      ::close(fd);
      fail(what, path, "grew past " + mib(max_bytes) + " while it was read");
    }
  }
  ::close(fd);
  return text;
}

}  // namespace flatflight::io
