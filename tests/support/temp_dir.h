#pragma once
// A fresh directory under the system's temporary directory for one test (or one test binary),
// removed with everything in it when the object goes: tests leave nothing behind in /tmp, and
// two runs at once (ctest -j) never share a name.

#include <stdlib.h>  // mkdtemp

#include <filesystem>
#include <string>
#include <system_error>

#include "flatflight/core/assert.h"

namespace flatflight::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "flatflight_test") {
    std::string pattern = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    FF_DEMAND(::mkdtemp(pattern.data()) != nullptr);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// The path of `name` inside it.
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace flatflight::testing
