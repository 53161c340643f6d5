// transform_plan.hpp: the shape-transformation planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <tuple>
#include <vector>

#include "../support/tolerances.hpp"
#include "test_support.hpp"

using htetro::HingeAnglesDeg;
using htetro::PlanStatus;
using htetro::Shape;
using htetro::TransformPlan;
using htetro_test::kAllShapes;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kClearance = 0.008;

bool same_angles(const HingeAnglesDeg& a, const HingeAnglesDeg& b) {
  return a.h[0] == b.h[0] && a.h[1] == b.h[1] && a.h[2] == b.h[2];
}

htetro::AnchoredChain<double> chain_at(const double deg[3]) {
  const double rad[3] = {deg[0] * kPi / 180, deg[1] * kPi / 180, deg[2] * kPi / 180};
  return htetro::anchored_chain(rad, 1.0);
}

// Smallest gap over all pairs, blocks of side 1 - clearance (units of l).
double min_gap(const double deg[3]) {
  return htetro::chain_min_gap(chain_at(deg), 1.0, kClearance);
}

struct Cost {
  int swept;
  int moves;
  bool operator<(const Cost& o) const { return std::tie(swept, moves) < std::tie(o.swept, o.moves); }
};

// Brute force: the cheapest sequence of at most max_len moves, each checked
// with sweep_is_clear, from `from` to `to`. Returns {-1, -1} when none.
class BruteForce {
 public:
  explicit BruteForce(bool rest_at_lock_points) : rest_(rest_at_lock_points) {}
  Cost cheapest(const HingeAnglesDeg& from, const HingeAnglesDeg& to, int max_len) {
    best_ = {-1, -1};
    search(from, to, {0, 0}, max_len);
    return best_;
  }

 private:
  bool clear(const HingeAnglesDeg& h, uint8_t k, int16_t to) {
    const auto key = std::make_tuple(h.h[0], h.h[1], h.h[2], k, to);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    const bool c = htetro::state_is_free(h, kClearance) && htetro::sweep_is_clear(h, k, to, kClearance);
    cache_[key] = c;
    return c;
  }
  void search(const HingeAnglesDeg& h, const HingeAnglesDeg& to, Cost c, int left) {
    if (same_angles(h, to)) {
      if (best_.swept < 0 || c < best_) best_ = c;
      return;
    }
    if (left == 0) return;
    for (uint8_t k = 0; k < 3; ++k) {
      for (int16_t a = 0; a <= 180; a = static_cast<int16_t>(a + 90)) {
        if (a == h.h[k]) continue;
        HingeAnglesDeg n = h;
        n.h[k] = a;
        if (rest_ && !same_angles(n, to) && htetro::unlocked_hinges(n) != 0) continue;
        if (!clear(h, k, a)) continue;
        search(n, to, {c.swept + std::abs(a - h.h[k]), c.moves + 1}, left - 1);
      }
    }
  }
  bool rest_;
  Cost best_{-1, -1};
  std::map<std::tuple<int16_t, int16_t, int16_t, uint8_t, int16_t>, bool> cache_;
};

TransformPlan plan(Shape a, Shape b, bool rest = true) {
  htetro::PlanOptions<double> o;
  o.rest_at_lock_points = rest;
  return htetro::plan_transformation(a, b, o);
}

}  // namespace

TEST(TransformGraph, ConstantCopyEqualsTheBuiltGraphInDoubleAndFloat) {
  const auto want = htetro::default_transition_graph();
  const auto d = htetro::build_transition_graph<double>(htetro::default_clearance<double>());
  const auto f = htetro::build_transition_graph<float>(htetro::default_clearance<float>());
  EXPECT_EQ(d.free_state, want.free_state);
  EXPECT_EQ(f.free_state, want.free_state);
  for (int s = 0; s < htetro::kLatticeStateCount; ++s) {
    EXPECT_EQ(d.free_move[s], want.free_move[s]) << "state " << s;
    EXPECT_EQ(f.free_move[s], want.free_move[s]) << "state " << s;
  }
  // Moves are symmetric: b reachable from a iff a from b.
  for (int s = 0; s < htetro::kLatticeStateCount; ++s) {
    const HingeAnglesDeg h = htetro::lattice_state_angles(static_cast<uint8_t>(s));
    for (int k = 0; k < 3; ++k) {
      for (int v = 0; v < 3; ++v) {
        if (!((want.free_move[s] >> (3 * k + v)) & 1)) continue;
        HingeAnglesDeg t = h;
        t.h[k] = static_cast<int16_t>(90 * v);
        const int d2 = htetro::lattice_state_index(t);
        EXPECT_TRUE((want.free_move[d2] >> (3 * k + h.h[k] / 90)) & 1) << s << " -> " << d2;
      }
    }
  }
}

TEST(TransformRange, AdjacentBlocksStayApartExactlyOnZeroTo180Degrees) {
  for (int k = 0; k < 3; ++k) {
    for (int a = -10; a <= 190; ++a) {
      double deg[3] = {0, 0, 0};
      deg[k] = a;
      const auto c = chain_at(deg);
      const double g = htetro::square_gap(c.block[k], c.block[k + 1], 1.0 - kClearance);
      if (a >= 0 && a <= 180) {
        EXPECT_GT(g, 0.0) << "hinge " << k + 1 << " at " << a;
      } else if (a <= -2 || a >= 182) {
        // Within ~0.9 deg outside the range the clearance still separates them.
        EXPECT_LT(g, 0.0) << "hinge " << k + 1 << " at " << a;
      }
    }
    // At the ends of the range the gap is the clearance itself.
    double deg[3] = {0, 0, 0};
    EXPECT_NEAR(htetro::square_gap(chain_at(deg).block[k], chain_at(deg).block[k + 1], 1.0 - kClearance),
                kClearance, htetro_test::kDoubleRoundoff);
  }
}

TEST(TransformRange, RefusesAnglesOutsideTheRangeAndOffTheLattice) {
  const HingeAnglesDeg ok = {{0, 0, 0}};
  const htetro::PlanOptions<double> o;
  EXPECT_EQ(htetro::plan_transformation({{-90, 0, 0}}, ok, o).status, PlanStatus::AngleOutOfRange);
  EXPECT_EQ(htetro::plan_transformation(ok, {{0, 270, 0}}, o).status, PlanStatus::AngleOutOfRange);
  EXPECT_EQ(htetro::plan_transformation(ok, {{0, 0, 45}}, o).status, PlanStatus::NotLatticeAngle);
  // (0, 180, 180): block 4 lands on block 2.
  EXPECT_EQ(htetro::plan_transformation(ok, {{0, 180, 180}}, o).status, PlanStatus::GoalOverlaps);
  EXPECT_EQ(htetro::plan_transformation({{90, 180, 0}}, ok, o).status, PlanStatus::StartOverlaps);
  // (90, 180, 90) is free but every move out of it collides.
  EXPECT_EQ(htetro::plan_transformation({{90, 180, 90}}, ok, o).status, PlanStatus::NoCollisionFreePath);
  EXPECT_EQ(htetro::plan_transformation(static_cast<Shape>(9), Shape::I, o).status, PlanStatus::BadShape);
  EXPECT_FALSE(htetro::sweep_is_clear<double>(ok, 0, -90, kClearance));
  EXPECT_FALSE(htetro::sweep_is_clear<double>(ok, 1, 270, kClearance));
  EXPECT_FALSE(htetro::sweep_is_clear<double>(ok, 3, 90, kClearance));
  EXPECT_STRNE(htetro::plan_status_name(PlanStatus::GoalOverlaps), "?");
}

TEST(TransformPlan, EveryOneOfThe42TransitionsHasAPlanThatEndsOnTheTarget) {
  int planned = 0;
  for (Shape a : kAllShapes) {
    for (Shape b : kAllShapes) {
      if (a == b) continue;
      const TransformPlan p = plan(a, b);
      ASSERT_EQ(p.status, PlanStatus::Ok) << htetro::shape_letter(a) << "->" << htetro::shape_letter(b)
                                          << ": " << htetro::plan_status_name(p.status);
      ++planned;
      ASSERT_GT(p.step_count, 0);
      HingeAnglesDeg h = htetro::hinge_angles_deg(a);
      int swept = 0;
      for (int j = 0; j < p.step_count; ++j) {
        const auto& s = p.step[j];
        ASSERT_LT(s.hinge, 3);
        EXPECT_EQ(s.from_deg, h.h[s.hinge]);
        EXPECT_NE(s.to_deg, s.from_deg);
        EXPECT_EQ(s.moving_blocks, htetro::moving_blocks_mask(s.hinge));
        EXPECT_EQ(s.moving_blocks & 0x02, 0) << "the anchor is listed as moving";
        EXPECT_EQ(s.magnets_released, htetro::lock_bit(s.hinge, s.from_deg));
        EXPECT_EQ(s.switches_confirm, htetro::lock_bit(s.hinge, s.to_deg));
        EXPECT_EQ(s.locks_held & htetro::hinge_lock_group(s.hinge), 0);
        EXPECT_EQ(s.locks_held | s.magnets_released, htetro::lock_mask(h));
        swept += std::abs(s.to_deg - s.from_deg);
        h.h[s.hinge] = s.to_deg;
        if (j + 1 < p.step_count) {
          EXPECT_EQ(htetro::unlocked_hinges(h), 0) << "rests unlatched";
        }
      }
      EXPECT_TRUE(same_angles(h, htetro::hinge_angles_deg(b)));
      EXPECT_EQ(p.swept_deg, swept);
      EXPECT_EQ(p.goal_unlocked, 0x00);  // every shape's hinges have a latch (lock_points.hpp)
    }
  }
  EXPECT_EQ(planned, 42);
}

TEST(TransformPlan, NoTwoFootprintsOverlapAtAnyInstantOfAnySweep) {
  // An independent, finer sampling than the planner's: 0.02 deg.
  for (Shape a : kAllShapes) {
    for (Shape b : kAllShapes) {
      if (a == b) continue;
      const TransformPlan p = plan(a, b);
      ASSERT_EQ(p.status, PlanStatus::Ok);
      const HingeAnglesDeg s0 = htetro::hinge_angles_deg(a);
      double deg[3] = {double(s0.h[0]), double(s0.h[1]), double(s0.h[2])};
      for (int j = 0; j < p.step_count; ++j) {
        const auto& s = p.step[j];
        const auto before = chain_at(deg);
        const int n = std::abs(s.to_deg - s.from_deg) * 50;
        double worst = 1e9;
        for (int i = 0; i <= n; ++i) {
          deg[s.hinge] = s.from_deg + (s.to_deg - s.from_deg) * double(i) / n;
          worst = std::min(worst, min_gap(deg));
          // The anchor and the rest of the fixed side never move.
          const auto now = chain_at(deg);
          for (int blk = 0; blk < 4; ++blk) {
            if ((s.moving_blocks >> blk) & 1) continue;
            EXPECT_EQ(now.block[blk].centre.x, before.block[blk].centre.x);
            EXPECT_EQ(now.block[blk].centre.y, before.block[blk].centre.y);
            EXPECT_EQ(now.block[blk].heading, before.block[blk].heading);
          }
        }
        EXPECT_GT(worst, 0.0) << htetro::shape_letter(a) << "->" << htetro::shape_letter(b) << " step " << j;
      }
    }
  }
}

TEST(TransformPlan, SweepCheckRejectsAMoveThatPassesThroughABlock) {
  // From (90, 90, 0), folding block 4 over to 180 deg ends in shape T, a free
  // state, but its far corner swings through block 1 on the way.
  const HingeAnglesDeg from = {{90, 90, 0}};
  EXPECT_TRUE(htetro::state_is_free(from, kClearance));
  EXPECT_TRUE(htetro::state_is_free(htetro::hinge_angles_deg(Shape::T), kClearance));
  EXPECT_FALSE(htetro::sweep_is_clear(from, 2, 180, kClearance));
  EXPECT_TRUE(htetro::sweep_is_clear(from, 2, 90, kClearance));
  // The independent check agrees that some instant overlaps.
  double worst = 1e9;
  for (int i = 0; i <= 1800; ++i) {
    const double deg[3] = {90, 90, i / 10.0};
    worst = std::min(worst, min_gap(deg));
  }
  EXPECT_LT(worst, 0.0);
}

TEST(TransformPlan, NoCheaperSequenceExistsUpToFiveMoves) {
  for (bool rest : {true, false}) {
    BruteForce bf(rest);
    for (Shape a : kAllShapes) {
      for (Shape b : kAllShapes) {
        if (a == b) continue;
        const TransformPlan p = plan(a, b, rest);
        ASSERT_EQ(p.status, PlanStatus::Ok);
        const Cost best = bf.cheapest(htetro::hinge_angles_deg(a), htetro::hinge_angles_deg(b), 5);
        ASSERT_GE(best.swept, 0) << htetro::shape_letter(a) << "->" << htetro::shape_letter(b);
        EXPECT_EQ(p.swept_deg, best.swept) << htetro::shape_letter(a) << "->" << htetro::shape_letter(b);
        EXPECT_EQ(p.step_count, best.moves) << htetro::shape_letter(a) << "->" << htetro::shape_letter(b);
      }
    }
  }
}

TEST(TransformPlan, KnownPlansAndTheirLockMasks) {
  // I -> O: one 180 deg swing of hinge 2, blocks 3 and 4 move.
  TransformPlan p = plan(Shape::I, Shape::O);
  ASSERT_EQ(p.step_count, 1);
  EXPECT_EQ(p.step[0].hinge, 1);
  EXPECT_EQ(p.step[0].from_deg, 0);
  EXPECT_EQ(p.step[0].to_deg, 180);
  EXPECT_EQ(p.step[0].moving_blocks, 0x0C);
  EXPECT_EQ(p.step[0].magnets_released, 0x04);
  EXPECT_EQ(p.step[0].switches_confirm, 0x10);
  EXPECT_EQ(p.step[0].locks_held, 0x21);
  EXPECT_EQ(p.swept_deg, 180);
  // S -> T: hinge 1 to 90 deg, block 1 moves; set 1 (block 1's top face)
  // confirms against block 4.
  p = plan(Shape::S, Shape::T);
  ASSERT_EQ(p.step_count, 1);
  EXPECT_EQ(p.step[0].hinge, 0);
  EXPECT_EQ(p.step[0].moving_blocks, 0x01);
  EXPECT_EQ(p.step[0].magnets_released, 0x01);
  EXPECT_EQ(p.step[0].switches_confirm, 0x02);
  EXPECT_EQ(p.swept_deg, 90);
  // T -> J: hinge 1 from 90 deg straight to 180 would sweep block 1 through
  // block 4; every plan with latched rests and without costs the same.
  EXPECT_EQ(plan(Shape::T, Shape::J, true).swept_deg, plan(Shape::T, Shape::J, false).swept_deg);
}

TEST(TransformPlan, SameStartAndGoalIsAnEmptyPlan) {
  const TransformPlan p = plan(Shape::S, Shape::S);
  EXPECT_EQ(p.status, PlanStatus::Ok);
  EXPECT_EQ(p.step_count, 0);
  EXPECT_EQ(p.swept_deg, 0);
}

TEST(TransformPlan, ConstantGraphGivesTheSamePlansAsTheBuiltOne) {
  const auto g = htetro::default_transition_graph();
  for (Shape a : kAllShapes) {
    for (Shape b : kAllShapes) {
      const TransformPlan p = plan(a, b);
      const TransformPlan q =
          htetro::plan_on_graph(g, htetro::hinge_angles_deg(a), htetro::hinge_angles_deg(b));
      ASSERT_EQ(p.step_count, q.step_count);
      EXPECT_EQ(p.swept_deg, q.swept_deg);
      for (int j = 0; j < p.step_count; ++j) {
        EXPECT_EQ(p.step[j].hinge, q.step[j].hinge);
        EXPECT_EQ(p.step[j].to_deg, q.step[j].to_deg);
      }
    }
  }
}

// The division-free lattice index (telemetry) equals lattice_state_index on
// every lattice state and on each angle from -400 to 400 deg in every slot.
TEST(LatticeIndex, ByCompareEqualsTheDivision) {
  for (int s = 0; s < htetro::kLatticeStateCount; ++s) {
    const HingeAnglesDeg h = htetro::lattice_state_angles(static_cast<uint8_t>(s));
    EXPECT_EQ(htetro::lattice_state_index_by_compare(h), s);
    for (int k = 0; k < 3; ++k) {
      for (int deg = -400; deg <= 400; ++deg) {
        HingeAnglesDeg t = h;
        t.h[k] = static_cast<int16_t>(deg);
        ASSERT_EQ(htetro::lattice_state_index_by_compare(t), htetro::lattice_state_index(t))
            << "state " << s << " hinge " << k << " at " << deg;
      }
    }
  }
}
