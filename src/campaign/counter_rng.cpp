#include "flatflight/campaign/counter_rng.h"

#include <cmath>
#include <numbers>

namespace flatflight::campaign {

std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t stream_of(const std::string& key) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char c : key) {
    h ^= c;
    h *= 0x100000001B3ull;
  }
  return h;
}

std::uint64_t CounterRng::word(std::uint64_t counter) const {
  // Each index mixed in at its own level, so that neighbouring indices give unrelated words.
  return mix64(mix64(mix64(mix64(seed) ^ flight) ^ stream) ^ counter);
}

double CounterRng::uniform(std::uint64_t counter) const {
  return static_cast<double>(word(counter) >> 11) * 0x1.0p-53;
}

double CounterRng::normal(std::uint64_t k) const {
  const double u1 = 1.0 - uniform(2 * k);  // (0, 1]: log is finite
  const double u2 = uniform(2 * k + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace flatflight::campaign
