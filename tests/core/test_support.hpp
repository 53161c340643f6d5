// Helpers shared by the core tests: a fixed-seed generator; the shape list
// (all_shapes.hpp, tests/support).
#pragma once

#include <array>
#include <cstdint>
#include <htetro/htetro.hpp>
#include <random>
#include <string>

#include "../support/all_shapes.hpp"

namespace htetro_test {

/// Uniform doubles from a fixed seed (mt19937_64 output is specified by the
/// standard, so the sequence is the same on every platform).
class Rng {
 public:
  explicit Rng(uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) {
    const double u = static_cast<double>(gen_() >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
  }

 private:
  std::mt19937_64 gen_;
};

}  // namespace htetro_test
