#pragma once
// Internal to flatflight (not installed): data files compiled into the library (CMake writes
// embedded_files.cpp from cmake/embedded_files.cpp.in).

#include <span>

namespace flatflight::io {

struct EmbeddedFile {
  const char* name;  ///< the file's name without directory and extension
  const char* text;  ///< its bytes
};

/// config/vehicles/*.yaml
std::span<const EmbeddedFile> vehicle_preset_files();
/// config/suites/*.yaml
std::span<const EmbeddedFile> suite_files();

}  // namespace flatflight::io
