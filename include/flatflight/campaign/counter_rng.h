#pragma once
// A counter-based random number generator: each number is a pure function of (seed, flight
// index, stream, counter), so flight i's draws are the same whichever thread, process or
// machine draws them, and in whatever order (Salmon et al. 2011 name the idea; this is the
// SplitMix64 finaliser (Steele, Lea & Flood 2014) applied to a combination of the four, which
// passes as a hash of its input, not a cryptographic one).
//
// A stream is one parameter's (the hash of its configuration key), so adding a parameter to a
// campaign does not change the others' draws.

#include <cstdint>
#include <string>

namespace flatflight::campaign {

/// SplitMix64's output function: a bijection of 64-bit words that mixes every input bit.
std::uint64_t mix64(std::uint64_t x);

/// FNV-1a of a text, the stream of a configuration key.
std::uint64_t stream_of(const std::string& key);

struct CounterRng {
  std::uint64_t seed = 1;
  std::uint64_t flight = 0;
  std::uint64_t stream = 0;
  /// The counter-th 64-bit word of this (seed, flight, stream).
  std::uint64_t word(std::uint64_t counter) const;
  /// Uniform on [0, 1), 53 bits.
  double uniform(std::uint64_t counter) const;
  /// Standard normal (Box-Muller from words 2k and 2k + 1).
  double normal(std::uint64_t k) const;
};

}  // namespace flatflight::campaign
