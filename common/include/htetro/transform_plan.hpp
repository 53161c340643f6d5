// The shape-transformation planner (issue 9; docs/transformation.md). The
// paper shows the seven shapes and the hinge chain (section II-A, Fig. 1c) but
// no planner: the model, clearance and cost below are the project's.
//
// Model (docs/kinematics.md, "Shapes from the hinge chain"; hinge_chain.hpp):
// the corner-hinge chain with block 2 as the anchor. A hinge state is the
// triple of hinge angles; lattice angles are 0, 90 and 180 deg, so there are
// 27 lattice states. A move turns ONE hinge from one lattice angle to another
// (possibly 0 -> 180 in one sweep) while the other two stay latched; it
// turns the blocks on the far side of the hinge from block 2 (hinge_chain.hpp).
//
// Allowed hinge range: [0, 180] deg. Turning about the UPPER corner of the
// shared edge, block k+1 sweeps the half plane above the edge line through
// the hinge for h in [0, 180], while block k lies below it; for h < 0 (or
// h > 180) block k+1 turns into block k at once. The range is enforced here
// (PlanStatus::AngleOutOfRange) and confirmed by the overlap check in
// tests/core/test_transform_plan.cpp (overlap at -5 and 185 deg, none inside).
//
// No overlap at any instant: block footprints are squares of side l (1 - c)
// (block_overlap.hpp), c = clearance fraction (default 0.008 = 2 mm at
// l = 0.25 m). A sweep of hinge k from a to b is checked at n + 1 equally
// spaced angles with step delta <= c / kMaxReach [rad], kMaxReach = 2.5 l,
// which bounds the distance from a hinge to any point of the blocks it moves
// (at most |H2 H3| + |H3 centre4| + half diagonal = 1 + sqrt(2) l for block 4
// about hinge 2). Between two samples every point of a moving block stays
// within R_b delta / 2 of its position at the nearer sample (R_b: that
// block's reach), so a sweep is accepted only if at every sample the
// separating-axis gap of every (moving, fixed) pair exceeds R_b delta / 2 <
// c / 2. Gaps are lower bounds of distances, so an accepted sweep never lets
// two footprints touch: the check is conservative (it may reject a sweep that
// passes closer than c / 2 to a block, never accept an overlapping one).
// Pairs on the same side of the hinge keep their relative pose and are
// checked once.
//
// Cost: total swept hinge angle [deg] first, then the number of moves.
// The search is Dijkstra over the 27 lattice states with that lexicographic
// cost (fixed arrays, no heap). The set of collision-free moves (the
// TransitionGraph) is built from the sweep check on the host; a constant copy
// for the default clearance (default_transition_graph) lets the AVR plan
// without running ~10^5 separating-axis tests (the test checks the copy).
//
// Locks: each step releases the set that latches the moving hinge at its
// start angle, must see the switch of the set at its end angle close, and
// keeps the other hinges' sets energised (lock_points.hpp). With
// rest_at_lock_points (default) intermediate states must be latched on
// every hinge; the start and the goal may not be (shape T's hinge 1).
#pragma once

#include <stdint.h>

#include "htetro/block_overlap.hpp"
#include "htetro/hinge_chain.hpp"
#include "htetro/lock_points.hpp"
#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

constexpr int16_t kHingeMinDeg = 0;
constexpr int16_t kHingeMaxDeg = 180;
constexpr int16_t kLatticeStepDeg = 90;
constexpr uint8_t kLatticeValues = 3;       ///< 0, 90, 180 deg
constexpr uint8_t kLatticeStateCount = 27;  ///< kLatticeValues ^ kHingeCount
constexpr uint8_t kMaxPlanSteps = 12;

/// Bound on the distance from a hinge to any point of the blocks it turns, in
/// units of l (1 + sqrt(2) = 2.414..., rounded up).
template <typename T>
constexpr T max_reach() {
  return static_cast<T>(2.5);
}

enum class PlanStatus : uint8_t {
  Ok = 0,
  AngleOutOfRange = 1,      ///< a start or goal angle is outside [0, 180] deg
  NotLatticeAngle = 2,      ///< a start or goal angle is not a multiple of 90 deg
  StartOverlaps = 3,        ///< blocks overlap in the start state
  GoalOverlaps = 4,         ///< blocks overlap in the goal state
  NoCollisionFreePath = 5,  ///< no sequence of collision-free moves reaches the goal
  TooManySteps = 6,         ///< the cheapest plan has more than kMaxPlanSteps moves
  BadShape = 7              ///< a Shape value outside the seven
};

inline const char* plan_status_name(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::AngleOutOfRange:
      return "hinge angle outside [0, 180] deg";
    case PlanStatus::NotLatticeAngle:
      return "hinge angle not a multiple of 90 deg";
    case PlanStatus::StartOverlaps:
      return "blocks overlap in the start state";
    case PlanStatus::GoalOverlaps:
      return "blocks overlap in the goal state";
    case PlanStatus::NoCollisionFreePath:
      return "no collision-free sequence of moves";
    case PlanStatus::TooManySteps:
      return "plan longer than kMaxPlanSteps";
    case PlanStatus::BadShape:
      return "unknown shape";
  }
  return "?";
}

/// One move: hinge `hinge` turns from from_deg to to_deg, the others latched.
struct PlanStep {
  uint8_t hinge;             ///< 0..2 (the paper's hinge 1..3)
  int16_t from_deg;          ///< start angle [deg]
  int16_t to_deg;            ///< end angle [deg]
  uint8_t moving_blocks;     ///< bit i: block i+1 turns (moving_blocks_mask)
  uint8_t magnets_released;  ///< bit k: set k is de-energised before the move (latch at from_deg)
  uint8_t switches_confirm;  ///< bit k: switch k must close at the end (latch at to_deg); 0: none exists
  uint8_t locks_held;        ///< bit k: set k of another hinge stays energised and closed throughout
};

struct TransformPlan {
  PlanStatus status;
  HingeAnglesDeg start;
  HingeAnglesDeg goal;
  uint8_t step_count;
  PlanStep step[kMaxPlanSteps];
  uint16_t swept_deg;     ///< cost: sum of |to - from| over the steps [deg]
  uint8_t goal_unlocked;  ///< bit k: hinge k has no latch at its goal angle
};

/// Collision-free lattice states and moves. free_move[s] bit 3 k + v: from
/// state s hinge k may turn to lattice value v (angle 90 v).
struct TransitionGraph {
  uint32_t free_state;  ///< bit s: state s has no overlap
  uint16_t free_move[kLatticeStateCount];
};

// --- lattice state indexing --------------------------------------------------

inline uint8_t lattice_state_index(const HingeAnglesDeg& h) {
  return static_cast<uint8_t>(h.h[0] / kLatticeStepDeg + kLatticeValues * (h.h[1] / kLatticeStepDeg) +
                              kLatticeValues * kLatticeValues * (h.h[2] / kLatticeStepDeg));
}

/// lattice_state_index without its three 16-bit divisions (~190 cycles each
/// on the AVR; the telemetry frame carries the index): each angle's digit by
/// comparisons on [0, 270) deg, the lattice's range, by the division
/// elsewhere. Equal to lattice_state_index for every input.
inline int16_t lattice_digit(int16_t deg) {
  if (deg >= 0 && deg < kLatticeValues * kLatticeStepDeg) {
    return static_cast<int16_t>(deg >= 2 * kLatticeStepDeg ? 2 : (deg >= kLatticeStepDeg ? 1 : 0));
  }
  return static_cast<int16_t>(deg / kLatticeStepDeg);
}
inline uint8_t lattice_state_index_by_compare(const HingeAnglesDeg& h) {
  static_assert(kLatticeValues == 3, "lattice_digit compares against the three lattice values");
  return static_cast<uint8_t>(lattice_digit(h.h[0]) + kLatticeValues * lattice_digit(h.h[1]) +
                              kLatticeValues * kLatticeValues * lattice_digit(h.h[2]));
}

inline HingeAnglesDeg lattice_state_angles(uint8_t s) {
  HingeAnglesDeg h;
  for (uint8_t k = 0; k < kHingeCount; ++k) {
    h.h[k] = static_cast<int16_t>((s % kLatticeValues) * kLatticeStepDeg);
    s = static_cast<uint8_t>(s / kLatticeValues);
  }
  return h;
}

inline bool hinge_angle_in_range(int16_t deg) {
  return deg >= kHingeMinDeg && deg <= kHingeMaxDeg;
}

/// Ok, AngleOutOfRange or NotLatticeAngle for a state.
inline PlanStatus check_lattice_state(const HingeAnglesDeg& h) {
  for (uint8_t k = 0; k < kHingeCount; ++k) {
    if (!hinge_angle_in_range(h.h[k])) return PlanStatus::AngleOutOfRange;
  }
  for (uint8_t k = 0; k < kHingeCount; ++k) {
    if (h.h[k] % kLatticeStepDeg != 0) return PlanStatus::NotLatticeAngle;
  }
  return PlanStatus::Ok;
}

// --- geometry checks --------------------------------------------------------

template <typename T>
AnchoredChain<T> anchored_chain_deg(const HingeAnglesDeg& h, T block_side) {
  const T rad[kHingeCount] = {sm::deg(static_cast<T>(h.h[0])), sm::deg(static_cast<T>(h.h[1])),
                              sm::deg(static_cast<T>(h.h[2]))};
  return anchored_chain(rad, block_side);
}

/// True when no two footprints (side 1 - clearance, in units of l) overlap
/// at hinge angles h [deg].
template <typename T>
bool state_is_free(const HingeAnglesDeg& h, T clearance) {
  return chain_min_gap(anchored_chain_deg<T>(h, static_cast<T>(1)), static_cast<T>(1), clearance) >
         static_cast<T>(0);
}

/// Sampled, conservative sweep check (see the header comment): true when
/// hinge `hinge` can turn from `from`'s angle to to_deg [deg] with the other
/// hinges locked and no two footprints ever overlapping. Works in units of l.
/// Angles outside [0, 180] are refused (false).
template <typename T>
bool sweep_is_clear(const HingeAnglesDeg& from, uint8_t hinge, int16_t to_deg, T clearance) {
  if (hinge >= kHingeCount || !(clearance > static_cast<T>(0))) return false;
  if (!hinge_angle_in_range(to_deg)) return false;
  for (uint8_t k = 0; k < kHingeCount; ++k) {
    if (!hinge_angle_in_range(from.h[k])) return false;
  }
  const T one = static_cast<T>(1);
  const T side = one - clearance;
  const uint8_t moving = moving_blocks_mask(hinge);
  T rad[kHingeCount] = {sm::deg(static_cast<T>(from.h[0])), sm::deg(static_cast<T>(from.h[1])),
                        sm::deg(static_cast<T>(from.h[2]))};
  // Pairs on one side of the hinge never change: check them once.
  {
    const AnchoredChain<T> a = anchored_chain(rad, one);
    for (uint8_t i = 0; i < kModuleCount; ++i) {
      for (uint8_t j = static_cast<uint8_t>(i + 1); j < kModuleCount; ++j) {
        const bool mi = (moving >> i) & 1u, mj = (moving >> j) & 1u;
        if (mi == mj && !(square_gap(a.block[i], a.block[j], side) > static_cast<T>(0))) return false;
      }
    }
  }
  const T a0 = rad[hinge];
  const T a1 = sm::deg(static_cast<T>(to_deg));
  const T span = sm::abs(a1 - a0);
  const T max_step = clearance / max_reach<T>();
  const uint16_t n = static_cast<uint16_t>(span / max_step) + 1u;
  const T step = span / static_cast<T>(n);
  const T half_diag = side * static_cast<T>(0.70710678118654752);
  for (uint16_t j = 0; j <= n; ++j) {
    rad[hinge] = a0 + (a1 - a0) * static_cast<T>(j) / static_cast<T>(n);
    const AnchoredChain<T> a = anchored_chain(rad, one);
    const Vec2<T> c = a.hinge[hinge];
    for (uint8_t b = 0; b < kModuleCount; ++b) {
      if (!((moving >> b) & 1u)) continue;
      const T dx = a.block[b].centre.x - c.x;
      const T dy = a.block[b].centre.y - c.y;
      const T reach = sm::sqrt(dx * dx + dy * dy) + half_diag;
      const T need = reach * step / static_cast<T>(2);
      for (uint8_t f = 0; f < kModuleCount; ++f) {
        if ((moving >> f) & 1u) continue;
        if (!(square_gap(a.block[b], a.block[f], side) > need)) return false;
      }
    }
  }
  return true;
}

/// Builds the graph of collision-free states and moves for a clearance
/// (81 sweeps, each checked once and used both ways).
template <typename T>
TransitionGraph build_transition_graph(T clearance) {
  TransitionGraph g;
  g.free_state = 0;
  for (uint8_t s = 0; s < kLatticeStateCount; ++s) {
    g.free_move[s] = 0;
    if (state_is_free(lattice_state_angles(s), clearance)) g.free_state |= (1ul << s);
  }
  for (uint8_t s = 0; s < kLatticeStateCount; ++s) {
    if (!((g.free_state >> s) & 1ul)) continue;
    const HingeAnglesDeg h = lattice_state_angles(s);
    for (uint8_t k = 0; k < kHingeCount; ++k) {
      const uint8_t cur = static_cast<uint8_t>(h.h[k] / kLatticeStepDeg);
      for (uint8_t v = static_cast<uint8_t>(cur + 1); v < kLatticeValues; ++v) {
        HingeAnglesDeg t = h;
        t.h[k] = static_cast<int16_t>(v * kLatticeStepDeg);
        const uint8_t d = lattice_state_index(t);
        if (!((g.free_state >> d) & 1ul)) continue;
        if (sweep_is_clear(h, k, t.h[k], clearance)) {
          g.free_move[s] = static_cast<uint16_t>(g.free_move[s] | (1u << (3 * k + v)));
          g.free_move[d] = static_cast<uint16_t>(g.free_move[d] | (1u << (3 * k + cur)));
        }
      }
    }
  }
  return g;
}

// --- search ---------------------------------------------------------------

/// The cheapest plan (swept angle, then moves) on graph g from `from` to
/// `to` [deg]. rest_at_lock_points: intermediate states must have a latch on
/// every hinge (lock_points.hpp).
inline TransformPlan plan_on_graph(const TransitionGraph& g, const HingeAnglesDeg& from,
                                   const HingeAnglesDeg& to, bool rest_at_lock_points = true) {
  TransformPlan p;
  p.status = PlanStatus::Ok;
  p.start = from;
  p.goal = to;
  p.step_count = 0;
  p.swept_deg = 0;
  p.goal_unlocked = 0;
  PlanStatus st = check_lattice_state(from);
  if (st == PlanStatus::Ok) st = check_lattice_state(to);
  if (st != PlanStatus::Ok) {
    p.status = st;
    return p;
  }
  p.goal_unlocked = unlocked_hinges(to);
  const uint8_t s0 = lattice_state_index(from);
  const uint8_t s1 = lattice_state_index(to);
  if (!((g.free_state >> s0) & 1ul)) {
    p.status = PlanStatus::StartOverlaps;
    return p;
  }
  if (!((g.free_state >> s1) & 1ul)) {
    p.status = PlanStatus::GoalOverlaps;
    return p;
  }
  const uint16_t kInf = 0xFFFF;
  uint16_t cost[kLatticeStateCount];
  uint8_t moves[kLatticeStateCount];
  uint8_t prev[kLatticeStateCount];
  bool done[kLatticeStateCount];
  for (uint8_t s = 0; s < kLatticeStateCount; ++s) {
    cost[s] = kInf;
    moves[s] = 0xFF;
    prev[s] = 0xFF;
    done[s] = false;
  }
  cost[s0] = 0;
  moves[s0] = 0;
  for (;;) {
    uint8_t u = 0xFF;
    for (uint8_t s = 0; s < kLatticeStateCount; ++s) {
      if (done[s] || cost[s] == kInf) continue;
      if (u == 0xFF || cost[s] < cost[u] || (cost[s] == cost[u] && moves[s] < moves[u])) u = s;
    }
    if (u == 0xFF || u == s1) break;
    done[u] = true;
    const HingeAnglesDeg h = lattice_state_angles(u);
    for (uint8_t k = 0; k < kHingeCount; ++k) {
      for (uint8_t v = 0; v < kLatticeValues; ++v) {
        if (!((g.free_move[u] >> (3 * k + v)) & 1u)) continue;
        HingeAnglesDeg t = h;
        t.h[k] = static_cast<int16_t>(v * kLatticeStepDeg);
        const uint8_t d = lattice_state_index(t);
        if (done[d]) continue;
        if (rest_at_lock_points && d != s1 && unlocked_hinges(t) != 0) continue;
        const int16_t sw = static_cast<int16_t>(t.h[k] - h.h[k]);
        const uint16_t c = static_cast<uint16_t>(cost[u] + (sw < 0 ? -sw : sw));
        const uint8_t m = static_cast<uint8_t>(moves[u] + 1);
        if (c < cost[d] || (c == cost[d] && m < moves[d])) {
          cost[d] = c;
          moves[d] = m;
          prev[d] = u;
        }
      }
    }
  }
  if (cost[s1] == kInf) {
    p.status = PlanStatus::NoCollisionFreePath;
    return p;
  }
  if (moves[s1] > kMaxPlanSteps) {
    p.status = PlanStatus::TooManySteps;
    return p;
  }
  p.step_count = moves[s1];
  p.swept_deg = cost[s1];
  uint8_t d = s1;
  for (uint8_t j = p.step_count; j > 0; --j) {
    const uint8_t u = prev[d];
    const HingeAnglesDeg a = lattice_state_angles(u);
    const HingeAnglesDeg b = lattice_state_angles(d);
    uint8_t k = 0;  // the one hinge that differs between consecutive states
    for (uint8_t q = 0; q < kHingeCount; ++q) {
      if (a.h[q] != b.h[q]) k = q;
    }
    PlanStep& s = p.step[j - 1];
    s.hinge = k;
    s.from_deg = a.h[k];
    s.to_deg = b.h[k];
    s.moving_blocks = moving_blocks_mask(k);
    s.magnets_released = lock_bit(k, a.h[k]);
    s.switches_confirm = lock_bit(k, b.h[k]);
    s.locks_held = static_cast<uint8_t>(lock_mask(a) & static_cast<uint8_t>(~hinge_lock_group(k)));
    d = u;
  }
  return p;
}

/// The collision-free moves for default_clearance(), as build_transition_graph
/// computes them (tests/core/test_transform_plan.cpp checks the copy).
inline TransitionGraph default_transition_graph();

template <typename T>
struct PlanOptions {
  T clearance = default_clearance<T>();  ///< footprint clearance, fraction of l
  bool rest_at_lock_points = true;       ///< intermediate states latched on every hinge
};

/// Plan between two hinge states [deg] for the given options (builds the
/// graph: host use; the AVR calls plan_on_graph(default_transition_graph(), ...)).
template <typename T>
TransformPlan plan_transformation(const HingeAnglesDeg& from, const HingeAnglesDeg& to,
                                  const PlanOptions<T>& opt = PlanOptions<T>()) {
  PlanStatus st = check_lattice_state(from);
  if (st == PlanStatus::Ok) st = check_lattice_state(to);
  if (st != PlanStatus::Ok) return plan_on_graph(TransitionGraph{0, {0}}, from, to, opt.rest_at_lock_points);
  return plan_on_graph(build_transition_graph(opt.clearance), from, to, opt.rest_at_lock_points);
}

/// Plan between two of the seven shapes.
template <typename T>
TransformPlan plan_transformation(Shape from, Shape to, const PlanOptions<T>& opt = PlanOptions<T>()) {
  if (static_cast<uint8_t>(from) >= kShapeCount || static_cast<uint8_t>(to) >= kShapeCount) {
    TransformPlan p;
    p.status = PlanStatus::BadShape;
    p.step_count = 0;
    p.swept_deg = 0;
    p.goal_unlocked = 0;
    p.start = {{0, 0, 0}};
    p.goal = {{0, 0, 0}};
    return p;
  }
  return plan_transformation(hinge_angles_deg(from), hinge_angles_deg(to), opt);
}

inline TransitionGraph default_transition_graph() {
  // Printed from build_transition_graph(0.008) (double and float agree; the
  // graph is the same for every clearance from 0.001 to 0.06). 19 of the 27
  // states are free; (90, 180, 90) is free but has no free move.
  const TransitionGraph g = {0x007D7E7Ful, {0x1B6, 0x195, 0x193, 0x1AE, 0x08D, 0x08B, 0x018, 0x000, 0x000,
                                            0x156, 0x155, 0x153, 0x14A, 0x049, 0x048, 0x000, 0x000, 0x000,
                                            0x0D6, 0x0D5, 0x0C3, 0x0CA, 0x009, 0x000, 0x000, 0x000, 0x000}};
  return g;
}

}  // namespace htetro
