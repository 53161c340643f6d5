// The hinge chain seen from the anchor block (issue 9, shape transformation;
// docs/transformation.md).
//
// Same corner-hinge model as shape.hpp (the paper's hinge chain, section II-A,
// Fig. 1c; docs/kinematics.md, "Shapes from the hinge chain"): hinge k (0-based k = 0, 1, 2 are the paper's
// hinges 1, 2, 3) joins blocks k and k+1 at the upper corner of their shared edge. In block k's chassis frame
// the hinge sits at its upper-right corner (l/2, l/2), in block k+1's at its upper-left corner (-l/2, l/2),
// and
//   heading(block k+1) = heading(block k) + h_k.
//
// During a transformation block 2 (index kAnchorBlock = 1) is the anchor: it
// does not move, so every pose here is given in block 2's chassis frame, with
// block 2's steering axis at the origin. Then:
//   block 1: heading -h_1,       centre = H1 + R(-h_1) (-l/2, -l/2), H1 = (-l/2, l/2)
//   block 3: heading h_2,        centre = H2 + R(h_2) (l/2, -l/2),   H2 = (l/2, l/2)
//   hinge 3: H3 = H2 + R(h_2) (l, 0)
//   block 4: heading h_2 + h_3,  centre = H3 + R(h_2 + h_3) (l/2, -l/2)
// chain_geometry() (shape.hpp) turns blocks k+1..4 about hinge k with block 1
// fixed; it differs from this only by the rigid motion that brings block 2 to
// the origin with heading 0 (tests/core/test_hinge_chain.cpp checks it).
//
// Moving side: turning hinge k with block 2 fixed moves the blocks on the far
// side of the hinge from block 2: hinge 1 -> block 1 only, hinge 2 -> blocks
// 3 and 4, hinge 3 -> block 4. They turn rigidly about the hinge point at
// the block rate s_k * dh_k/dt with s_1 = -1 (block 1's heading is -h_1) and
// s_2 = s_3 = +1.
#pragma once

#include <stdint.h>

#include "htetro/scalar_math.hpp"
#include "htetro/shape.hpp"

namespace htetro {

constexpr uint8_t kHingeCount = 3;
/// Index of the anchor block (the paper's block 2) during a transformation.
constexpr uint8_t kAnchorBlock = 1;

/// Bit i set: block i+1 turns when hinge `hinge` (0..2) moves with block 2 fixed.
inline uint8_t moving_blocks_mask(uint8_t hinge) {
  switch (hinge) {
    case 0:
      return 0x01;  // block 1
    case 1:
      return 0x0C;  // blocks 3, 4
    case 2:
      return 0x08;  // block 4
    default:
      return 0x00;
  }
}

/// s_k: the moving side's yaw rate is s_k * dh_k/dt (block 2 fixed).
inline int8_t moving_side_sign(uint8_t hinge) {
  return hinge == 0 ? -1 : 1;
}

template <typename T>
struct BlockPose {
  Vec2<T> centre;  ///< steering axis (block centre) in block 2's frame [m]
  T heading;       ///< chassis heading relative to block 2 [rad] (not wrapped)
};

template <typename T>
struct AnchoredChain {
  BlockPose<T> block[kModuleCount];
  Vec2<T> hinge[kHingeCount];  ///< hinge points in block 2's frame [m]
};

namespace detail {
template <typename T>
Vec2<T> rotate_add(Vec2<T> base, T angle, T x, T y) {
  const T c = sm::cos(angle);
  const T s = sm::sin(angle);
  return {base.x + c * x - s * y, base.y + s * x + c * y};
}
}  // namespace detail

/// Block poses and hinge points for hinge angles h[3] [rad], block side l [m],
/// in block 2's frame (see the header comment for the formulas).
template <typename T>
AnchoredChain<T> anchored_chain(const T hinge_rad[kHingeCount], T block_side) {
  const T half = block_side / static_cast<T>(2);
  const T zero = static_cast<T>(0);
  AnchoredChain<T> a;
  a.block[1] = {{zero, zero}, zero};
  a.hinge[0] = {-half, half};
  a.hinge[1] = {half, half};
  a.block[0] = {detail::rotate_add(a.hinge[0], -hinge_rad[0], -half, -half), -hinge_rad[0]};
  a.block[2] = {detail::rotate_add(a.hinge[1], hinge_rad[1], half, -half), hinge_rad[1]};
  a.hinge[2] = detail::rotate_add(a.hinge[1], hinge_rad[1], block_side, zero);
  const T h23 = hinge_rad[1] + hinge_rad[2];
  a.block[3] = {detail::rotate_add(a.hinge[2], h23, half, -half), h23};
  return a;
}

/// Vector from block b's steering axis to point q (block 2's frame), in block
/// b's own chassis frame [m].
template <typename T>
Vec2<T> to_block_frame(const BlockPose<T>& b, Vec2<T> q) {
  const T c = sm::cos(b.heading);
  const T s = sm::sin(b.heading);
  const T dx = q.x - b.centre.x;
  const T dy = q.y - b.centre.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

}  // namespace htetro
