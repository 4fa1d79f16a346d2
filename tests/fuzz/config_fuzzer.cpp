// libFuzzer target for the configuration reader: the input is a config file's text, or (when
// it starts with '=') a list of --set overrides, one per line. Every input must end in a valid
// Config or a flatflight::Error; anything else (another exception, a crash, a sanitizer report,
// unbounded memory) is a bug. A valid config must also survive its own dump: the text that
// `flatflight config` prints parses back to the same config.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "flatflight/core/errors.h"
#include "flatflight/io/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string text;
  std::vector<std::string> overrides;
  if (!input.empty() && input[0] == '=') {
    std::size_t start = 1;
    while (start <= input.size()) {
      const std::size_t end = std::min(input.find('\n', start), input.size());
      overrides.push_back(input.substr(start, end - start));
      start = end + 1;
    }
  } else {
    text = input;
  }
  try {
    const flatflight::io::Config c = flatflight::io::parse_config(text, overrides);
    const std::string dumped = flatflight::io::dump_config(c);
    if (flatflight::io::dump_config(flatflight::io::parse_config(dumped, {})) != dumped)
      std::abort();
  } catch (const flatflight::Error&) {
    // A clear error for bad input: expected.
  }
  return 0;
}
