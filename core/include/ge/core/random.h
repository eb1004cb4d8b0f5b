#pragma once

#include <cstdint>

namespace ge {

/// One step of SplitMix64: advances `state` and returns a well-mixed 64-bit value. Turns
/// seeds and ids into unrelated seeds for other generators.
std::uint64_t SplitMix64(std::uint64_t* state);

/// A small, fast generator (xoshiro256**) whose stream is fixed by (seed, stream): each
/// sampler draw or episode gets its own stream, so results do not depend on how work is
/// split between threads. Identical on every platform, unlike <random>'s distributions.
class Rng {
 public:
  Rng(std::uint64_t seed, std::uint64_t stream);

  std::uint64_t Next();
  /// Uniform in [0, 1), 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal, by Box-Muller from two uniforms (the second value is not kept, so
  /// that each call consumes the same two draws).
  double Gaussian();

 private:
  std::uint64_t s_[4];
};

}  // namespace ge
