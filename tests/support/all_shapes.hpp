// The seven shapes in the core's order, for every test that runs a case per
// shape (the one list: a new shape is added here and in htetro/shape.hpp).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <string>

#include "htetro/shape.hpp"

namespace htetro_test {

constexpr std::array<htetro::Shape, htetro::kShapeCount> kAllShapes = {
    htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
    htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};

/// Test-name suffix of a parameterised case: the shape's letter.
inline std::string shape_name(const testing::TestParamInfo<htetro::Shape>& info) {
  return std::string(1, htetro::shape_letter(info.param));
}

}  // namespace htetro_test
