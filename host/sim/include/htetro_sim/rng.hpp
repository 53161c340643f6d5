// Seeded pseudo-random numbers with explicitly implemented distributions.
//
// std::mt19937_64's output sequence is fixed by the C++ standard, but
// std::normal_distribution & co. are implementation-defined; so the
// distributions are written here and a run depends only on the seed.
#pragma once

#include <cstdint>
#include <random>

namespace htetro::host {

class Rng {
 public:
  /// seed: the run's seed; stream: an independent sub-stream id, so that
  /// adding draws to one consumer does not shift another's sequence.
  explicit Rng(uint64_t seed = 1, uint64_t stream = 0);

  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Standard normal N(0, 1) (Box-Muller, both values used).
  double normal();
  /// N(0, sigma^2); sigma == 0 returns 0 without drawing.
  double gaussian(double sigma);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// SplitMix64 finaliser: mixes (seed, stream) into one engine seed.
uint64_t mix_seed(uint64_t seed, uint64_t stream);

}  // namespace htetro::host
