// Hinge locks: which electromagnet / limit-switch (EM/LS) set holds which
// hinge at which lattice angle (issue 9; docs/transformation.md, "Locks").
//
// The paper's robot carries seven EM/LS sets: two on block 1, three on block
// 3, two on block 4, none on block 2 (the anchor). Set k is magnet k and the
// limit switch k beside it (bit k of the firmware's magnet and switch masks,
// firmware/app/config.hpp). A set on block b latches the hinge between b and
// its neighbour towards block 2, at one lattice angle:
//
//   set | block | hinge | angle
//   0   | 1     | 1     | 0
//   1   | 1     | 1     | 180, and 90 (shape T)
//   2   | 3     | 2     | 0
//   3   | 3     | 2     | 90
//   4   | 3     | 2     | 180
//   5   | 4     | 3     | 0
//   6   | 4     | 3     | 180
//
// Set 1 sits on block 1's top face (the face away from hinge 1's axis line):
// folded to 180 deg that face lies on block 2's top; at 90 deg in shape T the
// same face lies against block 4's side. So one set latches hinge 1 at both
// angles (docs/transformation.md, "Locks"), which keeps the paper's count of
// seven sets and gives every angle of the seven shapes a latch.
#pragma once

#include <stdint.h>

#include "htetro/hinge_chain.hpp"
#include "htetro/shape.hpp"

namespace htetro {

constexpr uint8_t kLockPointCount = 7;

/// No second angle (LockPoint::alt_angle_deg).
constexpr int16_t kNoAngle = -1;

struct LockPoint {
  uint8_t block;          ///< block carrying the set, 1..4 (paper numbering)
  uint8_t hinge;          ///< hinge index 0..2 (paper's hinge 1..3)
  int16_t angle_deg;      ///< the hinge angle it latches [deg]
  int16_t alt_angle_deg;  ///< a second angle it latches, or kNoAngle
};

/// Lock point of set k (0..6); set k >= 7 gives {0, 0xFF, 0, kNoAngle}.
inline LockPoint lock_point(uint8_t k) {
  switch (k) {
    case 0:
      return {1, 0, 0, kNoAngle};
    case 1:
      return {1, 0, 180, 90};
    case 2:
      return {3, 1, 0, kNoAngle};
    case 3:
      return {3, 1, 90, kNoAngle};
    case 4:
      return {3, 1, 180, kNoAngle};
    case 5:
      return {4, 2, 0, kNoAngle};
    case 6:
      return {4, 2, 180, kNoAngle};
    default:
      return {0, 0xFF, 0, kNoAngle};
  }
}

/// Whether set p latches its hinge at angle_deg.
inline bool latches_at(const LockPoint& p, int16_t angle_deg) {
  return p.angle_deg == angle_deg || (p.alt_angle_deg != kNoAngle && p.alt_angle_deg == angle_deg);
}

/// Bit of the set that latches `hinge` (0..2) at angle_deg, or 0 when no set does.
inline uint8_t lock_bit(uint8_t hinge, int16_t angle_deg) {
  for (uint8_t k = 0; k < kLockPointCount; ++k) {
    const LockPoint p = lock_point(k);
    if (p.hinge == hinge && latches_at(p, angle_deg)) return static_cast<uint8_t>(1u << k);
  }
  return 0;
}

/// All sets of one hinge: 0x03, 0x1C, 0x60 (the firmware's watch groups).
inline uint8_t hinge_lock_group(uint8_t hinge) {
  uint8_t m = 0;
  for (uint8_t k = 0; k < kLockPointCount; ++k) {
    if (lock_point(k).hinge == hinge) m = static_cast<uint8_t>(m | (1u << k));
  }
  return m;
}

/// Sets that hold a chain at hinge angles h (one per hinge that has a latch).
inline uint8_t lock_mask(const HingeAnglesDeg& h) {
  uint8_t m = 0;
  for (uint8_t k = 0; k < kHingeCount; ++k) m = static_cast<uint8_t>(m | lock_bit(k, h.h[k]));
  return m;
}

/// Bit k set: hinge k has no latch at its angle in h.
inline uint8_t unlocked_hinges(const HingeAnglesDeg& h) {
  uint8_t m = 0;
  for (uint8_t k = 0; k < kHingeCount; ++k) {
    if (lock_bit(k, h.h[k]) == 0) m = static_cast<uint8_t>(m | (1u << k));
  }
  return m;
}

/// The named shape whose latches are exactly the closed switches `closed`
/// (one closed set per hinge), or false when the switches name none (a
/// hinge without a closed set, or two closed sets on one hinge). Set 1
/// latches hinge 1 at 180 or 90 deg: the shape decides which.
inline bool shape_from_switches(uint8_t closed, Shape* out) {
  for (uint8_t s = 0; s < kShapeCount; ++s) {
    const uint8_t m = lock_mask(hinge_angles_deg(static_cast<Shape>(s)));
    if ((closed & 0x7F) == m) {
      *out = static_cast<Shape>(s);
      return true;
    }
  }
  return false;
}

}  // namespace htetro
