// hinge_chain.hpp, block_overlap.hpp, lock_points.hpp.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::HingeAnglesDeg;
using htetro::Shape;
using htetro_test::kAllShapes;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The anchored chain, moved so that its centroid is the origin (block 2's
// axes kept), must be chain_geometry: the two differ only by the rigid
// motion that holds block 2 still.
void expect_matches_chain_geometry(const double h[3], double l) {
  const auto a = htetro::anchored_chain(h, l);
  const auto g = htetro::chain_geometry(h, l);
  double mx = 0, my = 0;
  for (int i = 0; i < 4; ++i) {
    mx += a.block[i].centre.x / 4;
    my += a.block[i].centre.y / 4;
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(a.block[i].centre.x - mx, g.axis[i].x, htetro_test::kDoubleRoundoff) << "block " << i + 1;
    EXPECT_NEAR(a.block[i].centre.y - my, g.axis[i].y, htetro_test::kDoubleRoundoff) << "block " << i + 1;
    EXPECT_NEAR(htetro::sm::wrap_pi(a.block[i].heading - g.alpha[i]), 0.0, htetro_test::kDoubleRoundoff)
        << "block " << i + 1;
  }
}

}  // namespace

TEST(AnchoredChain, EqualsChainGeometryUpToTheMotionThatFixesBlock2) {
  htetro_test::Rng rng(9);
  for (int n = 0; n < 200; ++n) {
    const double h[3] = {rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi)};
    expect_matches_chain_geometry(h, 0.25);
  }
}

TEST(AnchoredChain, Block2IsTheOriginAndTheShapesCentresAreOnTheLattice) {
  for (Shape s : kAllShapes) {
    const HingeAnglesDeg d = htetro::hinge_angles_deg(s);
    const double h[3] = {d.h[0] * kPi / 180, d.h[1] * kPi / 180, d.h[2] * kPi / 180};
    expect_matches_chain_geometry(h, 1.0);
    const auto a = htetro::anchored_chain(h, 1.0);
    EXPECT_EQ(a.block[1].centre.x, 0.0);
    EXPECT_EQ(a.block[1].centre.y, 0.0);
    EXPECT_EQ(a.block[1].heading, 0.0);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(a.block[i].centre.x, std::round(a.block[i].centre.x), htetro_test::kDoubleRoundoff);
      EXPECT_NEAR(a.block[i].centre.y, std::round(a.block[i].centre.y), htetro_test::kDoubleRoundoff);
    }
  }
}

TEST(AnchoredChain, HingePointIsACornerOfBothBlocksItJoins) {
  htetro_test::Rng rng(10);
  for (int n = 0; n < 50; ++n) {
    const double h[3] = {rng.uniform(0, kPi), rng.uniform(0, kPi), rng.uniform(0, kPi)};
    const auto a = htetro::anchored_chain(h, 0.25);
    for (int k = 0; k < 3; ++k) {
      const auto lo = htetro::to_block_frame(a.block[k], a.hinge[k]);
      const auto hi = htetro::to_block_frame(a.block[k + 1], a.hinge[k]);
      EXPECT_NEAR(lo.x, 0.125, htetro_test::kDoubleRoundoff);  // upper-right corner of block k
      EXPECT_NEAR(lo.y, 0.125, htetro_test::kDoubleRoundoff);
      EXPECT_NEAR(hi.x, -0.125, htetro_test::kDoubleRoundoff);  // upper-left corner of block k+1
      EXPECT_NEAR(hi.y, 0.125, htetro_test::kDoubleRoundoff);
    }
  }
}

TEST(AnchoredChain, MovingSideTurnsAboutTheHingeAtTheSignedRate) {
  // A small change of hinge k moves exactly the blocks of moving_blocks_mask,
  // each rigidly about the hinge point by s_k * dh.
  const double h0[3] = {0.7, 1.1, 0.4};
  const double dh = 1e-3;
  const auto a = htetro::anchored_chain(h0, 0.25);
  for (uint8_t k = 0; k < 3; ++k) {
    double h1[3] = {h0[0], h0[1], h0[2]};
    h1[k] += dh;
    const auto b = htetro::anchored_chain(h1, 0.25);
    const double turn = htetro::moving_side_sign(k) * dh;
    const double c = std::cos(turn), s = std::sin(turn);
    const auto p = a.hinge[k];
    for (int i = 0; i < 4; ++i) {
      const bool moves = (htetro::moving_blocks_mask(k) >> i) & 1;
      const double dx = a.block[i].centre.x - p.x, dy = a.block[i].centre.y - p.y;
      const double ex = moves ? p.x + c * dx - s * dy : a.block[i].centre.x;
      const double ey = moves ? p.y + s * dx + c * dy : a.block[i].centre.y;
      EXPECT_NEAR(b.block[i].centre.x, ex, htetro_test::kDoubleRoundoff)
          << "hinge " << k + 1 << " block " << i + 1;
      EXPECT_NEAR(b.block[i].centre.y, ey, htetro_test::kDoubleRoundoff)
          << "hinge " << k + 1 << " block " << i + 1;
      EXPECT_NEAR(b.block[i].heading - a.block[i].heading, moves ? turn : 0.0, htetro_test::kDoubleRoundoff);
    }
  }
  EXPECT_EQ(htetro::moving_blocks_mask(0), 0x01);
  EXPECT_EQ(htetro::moving_blocks_mask(1), 0x0C);
  EXPECT_EQ(htetro::moving_blocks_mask(2), 0x08);
}

TEST(SquareGap, EqualsTheDistanceForAxisAlignedAndIsNegativeWhenOverlapping) {
  const htetro::BlockPose<double> a{{0, 0}, 0};
  EXPECT_NEAR(htetro::square_gap(a, {{1.0, 0}, 0}, 0.9), 0.1, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(htetro::square_gap(a, {{0.5, 0}, 0}, 1.0), -0.5, htetro_test::kDoubleRoundoff);
  // Diamond beside a square: along x the gap is 1.2 - 0.5 - sqrt(2)/2.
  EXPECT_NEAR(htetro::square_gap(a, {{1.2, 0}, kPi / 4}, 1.0), 1.2 - 0.5 - std::sqrt(0.5),
              htetro_test::kDoubleRoundoff);
  // Corner-to-corner, rotated: disjoint by the diamond's own axis only.
  EXPECT_GT(htetro::square_gap(a, {{0.5 + std::sqrt(0.5) + 0.01, 0.5 + 0.01}, kPi / 4}, 1.0), 0.0);
  EXPECT_LT(htetro::square_gap(a, {{0.7, 0.7}, kPi / 4}, 1.0), 0.0);
  EXPECT_NEAR(htetro::square_gap(a, {{0.9, 0.9}, kPi / 4}, 1.0), 0.9 * std::sqrt(2.0) - std::sqrt(0.5) - 0.5,
              htetro_test::kDoubleRoundoff);
}

TEST(SquareGap, IsALowerBoundOfTheCornerDistance) {
  htetro_test::Rng rng(11);
  for (int n = 0; n < 500; ++n) {
    const htetro::BlockPose<double> a{{0, 0}, rng.uniform(-kPi, kPi)};
    const htetro::BlockPose<double> b{{rng.uniform(-3, 3), rng.uniform(-3, 3)}, rng.uniform(-kPi, kPi)};
    const double g = htetro::square_gap(a, b, 1.0);
    if (g <= 0) continue;
    // Distance from each corner of b to square a (point-to-box in a's frame) bounds the distance from above.
    double dmin = 1e9;
    for (int cx = -1; cx <= 1; cx += 2) {
      for (int cy = -1; cy <= 1; cy += 2) {
        const double px = b.centre.x + 0.5 * (cx * std::cos(b.heading) - cy * std::sin(b.heading));
        const double py = b.centre.y + 0.5 * (cx * std::sin(b.heading) + cy * std::cos(b.heading));
        const double lx = std::cos(a.heading) * px + std::sin(a.heading) * py;
        const double ly = -std::sin(a.heading) * px + std::cos(a.heading) * py;
        const double ox = std::max(0.0, std::abs(lx) - 0.5), oy = std::max(0.0, std::abs(ly) - 0.5);
        dmin = std::min(dmin, std::hypot(ox, oy));
      }
    }
    EXPECT_LE(g, dmin + 1e-12);
  }
}

TEST(LockPoints, SevenSetsTwoOnBlock1ThreeOnBlock3TwoOnBlock4) {
  int per_block[5] = {0, 0, 0, 0, 0};
  for (uint8_t k = 0; k < htetro::kLockPointCount; ++k) per_block[htetro::lock_point(k).block]++;
  EXPECT_EQ(per_block[1], 2);
  EXPECT_EQ(per_block[2], 0);
  EXPECT_EQ(per_block[3], 3);
  EXPECT_EQ(per_block[4], 2);
  EXPECT_EQ(htetro::hinge_lock_group(0), 0x03);
  EXPECT_EQ(htetro::hinge_lock_group(1), 0x1C);
  EXPECT_EQ(htetro::hinge_lock_group(2), 0x60);
  EXPECT_EQ(htetro::lock_bit(1, 90), 0x08);
  EXPECT_EQ(htetro::lock_bit(2, 180), 0x40);
  EXPECT_EQ(htetro::lock_bit(0, 90), 0x02);  // set 1 also latches hinge 1 at 90 deg (shape T)
  EXPECT_EQ(htetro::lock_bit(2, 90), 0x00);  // hinge 3 at 90 deg: no shape, no latch
}

TEST(LockPoints, EveryShapeIsLatchedOnEveryHinge) {
  for (Shape s : kAllShapes) {
    const HingeAnglesDeg h = htetro::hinge_angles_deg(s);
    EXPECT_EQ(htetro::unlocked_hinges(h), 0x00) << htetro::shape_letter(s);
    // One set per hinge, each in its hinge's group.
    for (uint8_t k = 0; k < 3; ++k) {
      const int bits = __builtin_popcount(htetro::lock_mask(h) & htetro::hinge_lock_group(k));
      EXPECT_EQ(bits, 1) << htetro::shape_letter(s) << " hinge " << k + 1;
    }
  }
}

// The core's lock points and the firmware's default lock table name the same
// sets for every shape (the firmware's table is configurable; its default
// must be the model's).
TEST(LockPoints, MaskOfEveryShapeIsTheFirmwareDefault) {
  const uint8_t expected[7] = {0x25, 0x45, 0x2A, 0x31, 0x4A, 0x49, 0x26};  // I L Z O T S J
  for (Shape s : kAllShapes) {
    EXPECT_EQ(htetro::lock_mask(htetro::hinge_angles_deg(s)), expected[static_cast<int>(s)])
        << htetro::shape_letter(s);
  }
}
