// Helpers shared by the core tests: a fixed-seed generator and shape lists.
#pragma once

#include <htetro/htetro.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <string>

namespace htetro_test {

constexpr std::array<htetro::Shape, 7> kAllShapes = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z,
                                                     htetro::Shape::O, htetro::Shape::T, htetro::Shape::S,
                                                     htetro::Shape::J};

inline std::string shape_name(const testing::TestParamInfo<htetro::Shape>& info) {
  return std::string(1, htetro::shape_letter(info.param));
}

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
