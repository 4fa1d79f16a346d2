#include "flatflight/io/output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "flatflight/core/assert.h"
#include "flatflight/core/errors.h"

namespace flatflight::io {
namespace fs = std::filesystem;
namespace {

std::string errno_text() { return std::strerror(errno); }

void write_all(int fd, const std::string& content, const std::string& what) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error("cannot write '" + what + "': " + errno_text());
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) throw Error("cannot write '" + what + "': " + errno_text());
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

fs::path parent_of(const fs::path& p) {
  const fs::path parent = p.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// --- cleanup on a signal: only async-signal-safe calls (open, getdents64, unlinkat, rmdir) ---
char g_cleanup_path[4096];  // a temporary file or a staging directory; empty when none
bool g_cleanup_is_dir = false;
struct sigaction g_previous[3];
constexpr int kSignals[3] = {SIGINT, SIGTERM, SIGHUP};

void empty_directory_signal_safe(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[8192];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      struct Entry {
        unsigned long long ino;
        long long off;
        unsigned short reclen;
        unsigned char type;
        char name[1];
      };
      const auto* e = reinterpret_cast<const Entry*>(buf + off);
      const bool dot =
          e->name[0] == '.' && (e->name[1] == 0 || (e->name[1] == '.' && e->name[2] == 0));
      if (!dot) ::unlinkat(fd, e->name, 0);
      off += e->reclen;
    }
  }
  ::close(fd);
}

extern "C" void cleanup_and_reraise(int sig) {
  if (g_cleanup_path[0] != 0) {
    if (g_cleanup_is_dir) {
      empty_directory_signal_safe(g_cleanup_path);
      ::rmdir(g_cleanup_path);
    } else {
      ::unlink(g_cleanup_path);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void arm_cleanup(const std::string& path, bool is_dir) {
  FF_DEMAND(g_cleanup_path[0] == 0 && path.size() < sizeof g_cleanup_path);
  std::memcpy(g_cleanup_path, path.c_str(), path.size() + 1);
  g_cleanup_is_dir = is_dir;
  struct sigaction sa {};
  sa.sa_handler = cleanup_and_reraise;
  sigemptyset(&sa.sa_mask);
  for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &sa, &g_previous[i]);
}

void disarm_cleanup() {
  for (int i = 0; i < 3; ++i) ::sigaction(kSignals[i], &g_previous[i], nullptr);
  g_cleanup_path[0] = 0;
}

// Files that `flatflight fly`, `compare`, `plan` and `campaign` write: a directory holding only
// these is an earlier run even without the marker.
bool written_by_flatflight(const std::string& name) {
  auto ends = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() >= n && name.compare(name.size() - n, n, suffix) == 0;
  };
  return name == kRunMarker || name == "log.csv" || name == "summary.json" ||
         name == "config.yaml" || name == "compare.csv" || name == "compare.json" ||
         name == "pieces.csv" || name == "profile.csv" || name == "plan.csv" ||
         name == "plan.json" || name == "course.json" || name == "suite.csv" ||
         name == "suite.json" || name == "flights.csv" || name == "base.yaml" ||
         (name.rfind("log_", 0) == 0 && ends(".csv")) || ends(".png") || ends(".html") ||
         ends(".mp4");
}

// Staging directories of this target left by runs that were killed: a live run holds a lock on
// its own (flock, released by the kernel when the process dies), so one that can be locked is
// stale and is removed, if older than a few seconds (not one made this instant, not locked yet).
void remove_stale_staging(const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".staging-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent_of(target), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !e.is_directory(ec) || e.is_symlink(ec)) continue;
    const auto age = fs::file_time_type::clock::now() - fs::last_write_time(e.path(), ec);
    if (ec || age < std::chrono::seconds(5)) continue;
    const int fd = ::open(e.path().c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) fs::remove_all(e.path(), ec);
    ::close(fd);
  }
}

// The permissions a new directory gets from the umask (mkdtemp's are 0700).
mode_t directory_mode() {
  const mode_t mask = ::umask(022);
  ::umask(mask);
  return 0777 & ~mask;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  const fs::path target(path);
  std::string tmp = (parent_of(target) / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = ::mkostemp(tmp.data(), O_CLOEXEC);  // O_EXCL: never opens what is there
  if (fd < 0) throw Error("cannot write '" + path + "': " + errno_text());
  arm_cleanup(tmp, false);
  try {
    write_all(fd, content, path);
    ::fchmod(fd, 0644);
    ::close(fd);
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      throw Error("cannot write '" + path + "': " + errno_text());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    disarm_cleanup();
    throw;
  }
  disarm_cleanup();
  sync_directory(parent_of(target));
}

RunDirectory::RunDirectory(std::string dir) : dir_(std::move(dir)) {
  const fs::path target(dir_);
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..")
    throw Error("--out '" + dir_ + "': name a directory (not '.', '..' or a path ending in '/')");
  std::error_code ec;
  const auto status = fs::symlink_status(target, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw Error("--out '" + dir_ + "' exists and is not a directory");
    for (const auto& e : fs::directory_iterator(target, ec))
      if (!e.is_regular_file() || !written_by_flatflight(e.path().filename().string()))
        throw Error("--out '" + dir_ + "' holds '" + e.path().filename().string() +
                    "', which flatflight did not write: choose a new or empty directory (a "
                    "run directory is replaced whole)");
  }
  fs::create_directories(parent_of(target), ec);
  remove_stale_staging(target);
  std::string tmp =
      (parent_of(target) / ("." + target.filename().string() + ".staging-XXXXXX")).string();
  if (::mkdtemp(tmp.data()) == nullptr)
    throw Error("cannot create the output directory '" + dir_ + "': " + errno_text());
  staging_ = tmp;
  staging_fd_ = ::open(staging_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (staging_fd_ < 0) {
    ::rmdir(staging_.c_str());
    throw Error("cannot open the staging directory '" + staging_ + "': " + errno_text());
  }
  ::flock(staging_fd_, LOCK_EX);  // alive: not stale (remove_stale_staging)
  ::fchmod(staging_fd_, directory_mode());
  arm_cleanup(staging_, true);
}

RunDirectory::~RunDirectory() {
  if (staging_fd_ >= 0) ::close(staging_fd_);
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  disarm_cleanup();
}

void RunDirectory::write(const std::string& name, const std::string& content) {
  FF_DEMAND(!committed_ && !name.empty() && name.find('/') == std::string::npos);
  const int fd = ::openat(staging_fd_, name.c_str(),
                          O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("cannot write '" + dir_ + "/" + name + "': " + errno_text());
  try {
    write_all(fd, content, dir_ + "/" + name);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

void RunDirectory::commit() {
  FF_DEMAND(!committed_);
  write(kRunMarker, "a flatflight run directory: replaced whole by the next run\n");
  ::fsync(staging_fd_);
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(dir_, ec));
  if (exists) {
    // Swap the staging directory and the old run in one step, then remove the old run.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0)
      throw Error("cannot replace '" + dir_ + "': " + errno_text());
    committed_ = true;
    fs::remove_all(staging_, ec);  // now the old run
  } else {
    if (::rename(staging_.c_str(), dir_.c_str()) != 0)
      throw Error("cannot create '" + dir_ + "': " + errno_text());
    committed_ = true;
  }
  sync_directory(parent_of(fs::path(dir_)));
  disarm_cleanup();
}

}  // namespace flatflight::io
