#pragma once
// The project's own pseudo-random numbers, so that a seed gives the same
// draws on every standard library and machine (std::normal_distribution and
// friends are implementation-defined; their output differs between
// libstdc++ and libc++).
//
// Generator: xoshiro256** (Blackman and Vigna, 2018), seeded through
// SplitMix64 from a list of integer keys, e.g. {seed, robot index}: streams
// with different keys are independent for any practical purpose.
// Uniform doubles take the top 53 bits; normal draws use the Box–Muller
// transform, both halves: each pair of uniforms gives a cosine draw, and the
// sine draw is kept for the next call. A stream's draws depend only on its
// keys and how many were taken from it before.

#include <array>
#include <cstdint>
#include <initializer_list>

namespace cot {

class Random {
 public:
  // A stream fixed by `keys` alone (order matters).
  explicit Random(std::initializer_list<std::uint64_t> keys);

  std::uint64_t next_u64();
  // Uniform in [0, 1).
  double uniform();
  // Standard normal: mean 0, standard deviation 1.
  double normal();

 private:
  std::array<std::uint64_t, 4> state_{};
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace cot
