#pragma once
/// core/Rng: a seeded, portable random number generator (xoshiro256** seeded by
/// SplitMix64). Every distribution is implemented here, not taken from <random>,
/// whose distributions differ between standard libraries: the same seed gives the
/// same numbers on every build, which determinism and replays depend on.

#include <array>
#include <cstdint>

namespace tako {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0);

  /// Next raw 64-bit value.
  std::uint64_t nextU64();
  /// Uniform in [0, 1), 53 random bits.
  double uniform01();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [0, n), without modulo bias. n > 0.
  std::uint64_t below(std::uint64_t n);
  /// Standard normal (mean 0, standard deviation 1), Marsaglia's polar method.
  double normal();
  /// Normal with the given mean and standard deviation.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

  /// An independent generator for a named sub-stream (e.g. one per kite or per gust
  /// source), so adding a consumer does not shift the numbers another one sees.
  Rng fork(std::uint64_t streamId) const;

  /// The full state, for hashing and snapshots.
  const std::array<std::uint64_t, 4>& state() const { return m_state; }

 private:
  std::array<std::uint64_t, 4> m_state{};
  double m_spareNormal = 0.0;
  bool m_hasSpare = false;
};

}  // namespace tako
