#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::Shape;
using htetro_test::kAllShapes;

namespace {

using Cell = std::pair<int, int>;

// Integer cells of the four blocks with side 1.
std::vector<Cell> cells_of(Shape s) {
  const auto g = htetro::shape_geometry<double>(s, 1.0);
  // Centres sit on a grid offset by the centroid; shift block 1 to (0, 0).
  std::vector<Cell> cells;
  for (int i = 0; i < 4; ++i) {
    cells.emplace_back(static_cast<int>(std::lround(g.axis[i].x - g.axis[0].x)),
                       static_cast<int>(std::lround(g.axis[i].y - g.axis[0].y)));
  }
  return cells;
}

std::vector<Cell> normalised(std::vector<Cell> c) {
  int mx = 1000, my = 1000;
  for (auto& p : c) {
    mx = std::min(mx, p.first);
    my = std::min(my, p.second);
  }
  for (auto& p : c) p = {p.first - mx, p.second - my};
  std::sort(c.begin(), c.end());
  return c;
}

// True when a and b are the same free tetromino up to rotation only (so that
// mirror images, L/J and S/Z, are told apart).
bool same_up_to_rotation(std::vector<Cell> a, const std::vector<Cell>& b) {
  const auto nb = normalised(b);
  for (int r = 0; r < 4; ++r) {
    if (normalised(a) == nb) return true;
    for (auto& p : a) p = {-p.second, p.first};
  }
  return false;
}

std::vector<Cell> canonical(Shape s) {
  switch (s) {
    case Shape::I:
      return {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    case Shape::O:
      return {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    case Shape::T:
      return {{0, 1}, {1, 1}, {2, 1}, {1, 0}};
    case Shape::S:
      return {{0, 0}, {1, 0}, {1, 1}, {2, 1}};
    case Shape::Z:
      return {{0, 1}, {1, 1}, {1, 0}, {2, 0}};
    case Shape::L:
      return {{0, 0}, {1, 0}, {2, 0}, {2, 1}};
    case Shape::J:
      return {{0, 1}, {0, 0}, {1, 0}, {2, 0}};
  }
  return {};
}

class ShapeGeometryTest : public testing::TestWithParam<Shape> {};

TEST_P(ShapeGeometryTest, BlocksFormTheNamedTetrominoAndNoOther) {
  const auto cells = cells_of(GetParam());
  for (Shape other : kAllShapes) {
    EXPECT_EQ(same_up_to_rotation(cells, canonical(other)), other == GetParam())
        << "shape " << htetro::shape_letter(GetParam()) << " vs " << htetro::shape_letter(other);
  }
}

TEST_P(ShapeGeometryTest, NoTwoBlocksOverlapAndTheChainIsConnected) {
  const auto cells = cells_of(GetParam());
  EXPECT_EQ(std::set<Cell>(cells.begin(), cells.end()).size(), 4u);
  // Consecutive blocks of the chain share an edge or (S, T, Z's 90 deg hinge) a corner.
  for (size_t i = 0; i < 3; ++i) {
    const int dx = std::abs(cells[i + 1].first - cells[i].first);
    const int dy = std::abs(cells[i + 1].second - cells[i].second);
    EXPECT_LE(std::max(dx, dy), 1) << "blocks " << i + 1 << " and " << i + 2;
  }
}

TEST_P(ShapeGeometryTest, CentroidOfTheAxesIsTheOrigin) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  double sx = 0, sy = 0;
  for (const auto& a : g.axis) {
    sx += a.x;
    sy += a.y;
  }
  EXPECT_NEAR(sx, 0.0, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(sy, 0.0, htetro_test::kDoubleRoundoff);
}

TEST_P(ShapeGeometryTest, BlockTwoDefinesTheBodyAxes) {
  const auto g = htetro::shape_geometry<double>(GetParam(), 0.25);
  EXPECT_DOUBLE_EQ(g.alpha[1], 0.0);
  // Block 3 hangs off block 2's +x edge unless hinge 2 is folded (O, S, T, Z).
  const auto h = htetro::hinge_angles_deg(GetParam());
  // Blocks 1 and 2 share an edge, or only a corner across a 90 deg hinge.
  const double d12 = (h.h[0] % 180 == 0) ? 0.25 : 0.25 * std::sqrt(2.0);
  EXPECT_NEAR(std::hypot(g.axis[0].x - g.axis[1].x, g.axis[0].y - g.axis[1].y), d12,
              htetro_test::kDoubleRoundoff);
  if (h.h[1] == 0) {
    EXPECT_NEAR(g.axis[2].x - g.axis[1].x, 0.25, htetro_test::kDoubleRoundoff);
    EXPECT_NEAR(g.axis[2].y, g.axis[1].y, htetro_test::kDoubleRoundoff);
  }
}

TEST_P(ShapeGeometryTest, FloatGeometryMatchesDouble) {
  const auto gd = htetro::shape_geometry<double>(GetParam(), 0.25);
  const auto gf = htetro::shape_geometry<float>(GetParam(), 0.25f);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(gf.axis[i].x, gd.axis[i].x, htetro_test::kFloatRoundoff);
    EXPECT_NEAR(gf.axis[i].y, gd.axis[i].y, htetro_test::kFloatRoundoff);
    EXPECT_NEAR(std::remainder(static_cast<double>(gf.alpha[i]) - gd.alpha[i], 2 * M_PI), 0.0,
                htetro_test::kFloatRoundoff);
  }
}

INSTANTIATE_TEST_SUITE_P(AllShapes, ShapeGeometryTest, testing::ValuesIn(kAllShapes),
                         htetro_test::shape_name);

// The conventions' table (block side 1), checked value by value for three shapes.
TEST(ShapeGeometry, MatchesTheConventionsTableForOSAndT) {
  struct Row {
    Shape s;
    double xy[8];
    double alpha_deg[4];
  };
  const Row rows[] = {
      {Shape::O, {-0.5, -0.5, 0.5, -0.5, 0.5, 0.5, -0.5, 0.5}, {0, 0, 180, 180}},
      {Shape::S, {-1.0, -0.5, 0.0, -0.5, 1.0, 0.5, 0.0, 0.5}, {0, 0, 90, -90}},
      {Shape::T, {-1.0, 0.25, 0.0, -0.75, 1.0, 0.25, 0.0, 0.25}, {-90, 0, 90, -90}},
      {Shape::Z, {-0.5, 0.0, -0.5, -1.0, 0.5, 0.0, 0.5, 1.0}, {180, 0, 90, 90}},
  };
  for (const auto& r : rows) {
    const auto g = htetro::shape_geometry<double>(r.s, 1.0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(g.axis[i].x, r.xy[2 * i], htetro_test::kDoubleRoundoff) << htetro::shape_letter(r.s) << i;
      EXPECT_NEAR(g.axis[i].y, r.xy[2 * i + 1], htetro_test::kDoubleRoundoff)
          << htetro::shape_letter(r.s) << i;
      EXPECT_NEAR(std::remainder(g.alpha[i] - r.alpha_deg[i] * M_PI / 180, 2 * M_PI), 0.0,
                  htetro_test::kDoubleRoundoff);
    }
  }
}

TEST(ShapeLetters, RoundTripAndRejectUnknown) {
  for (Shape s : kAllShapes) {
    Shape back = Shape::I;
    ASSERT_TRUE(htetro::shape_from_letter(htetro::shape_letter(s), &back));
    EXPECT_EQ(back, s);
  }
  Shape out = Shape::O;
  EXPECT_TRUE(htetro::shape_from_letter('z', &out));
  EXPECT_EQ(out, Shape::Z);
  EXPECT_FALSE(htetro::shape_from_letter('X', &out));
  EXPECT_FALSE(htetro::shape_from_letter('\0', &out));
}

TEST(LateralSpan, IShapeAcrossAndAlongItsLength) {
  const auto g = htetro::shape_geometry<double>(Shape::I, 0.25);
  EXPECT_NEAR(htetro::lateral_span(g, 0.0), 0.0, htetro_test::kDoubleRoundoff);  // driving along the line
  EXPECT_NEAR(htetro::lateral_span(g, M_PI / 2), 0.75, htetro_test::kDoubleRoundoff);  // driving across: 3 l
}

TEST(LateralSpan, OShapeDiagonalIsTheDiagonalOfTheAxes) {
  const auto g = htetro::shape_geometry<double>(Shape::O, 0.25);
  EXPECT_NEAR(htetro::lateral_span(g, 0.0), 0.25, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(htetro::lateral_span(g, M_PI / 4), 0.25 * std::sqrt(2.0), htetro_test::kDoubleRoundoff);
}

}  // namespace
