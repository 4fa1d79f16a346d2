#pragma once
// A file of the source tree read whole (a shipped configuration, a doc), for tests whose target
// defines FLATFLIGHT_SOURCE_DIR; empty when it cannot be read (the test asserts it is not).

#include <fstream>
#include <sstream>
#include <string>

namespace flatflight::testing {

inline std::string source_file(const std::string& path) {
  std::ifstream in(std::string(FLATFLIGHT_SOURCE_DIR) + "/" + path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace flatflight::testing
