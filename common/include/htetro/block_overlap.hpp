// Overlap of two square blocks by the separating-axis test (issue 9;
// docs/transformation.md, "Clearance").
//
// Each block's footprint is a square of side l (1 - c) centred on its
// steering axis and aligned with its chassis, where c is the clearance as a
// fraction of the lattice pitch l (default 0.008: 2 mm at l = 0.25 m). Blocks
// that share an edge on the lattice are then c l apart, not touching.
//
// square_gap() returns the largest separation of the two squares' projections
// over the four candidate axes (the edge normals of both squares). For two
// convex polygons it is positive exactly when they are disjoint (separating
// axis theorem), and a positive value is a lower bound of their Euclidean
// distance, because projection onto a unit axis never lengthens a segment.
// The sweep check of transform_plan.hpp relies on that bound.
#pragma once

#include "htetro/hinge_chain.hpp"
#include "htetro/scalar_math.hpp"

namespace htetro {

/// Default clearance as a fraction of the block side: 2 mm at l = 0.25 m.
template <typename T>
constexpr T default_clearance() {
  return static_cast<T>(0.008);
}

namespace detail {
/// Half extent of a square of half side h and heading th along unit axis (nx, ny).
template <typename T>
T square_half_extent(T h, T th, T nx, T ny) {
  const T c = sm::cos(th);
  const T s = sm::sin(th);
  return h * (sm::abs(c * nx + s * ny) + sm::abs(-s * nx + c * ny));
}
}  // namespace detail

/// Largest projected gap of two squares of side `side` at poses a, b [m];
/// > 0 iff they are disjoint, and then <= their distance.
template <typename T>
T square_gap(const BlockPose<T>& a, const BlockPose<T>& b, T side) {
  const T h = side / static_cast<T>(2);
  const T dx = b.centre.x - a.centre.x;
  const T dy = b.centre.y - a.centre.y;
  const T heading[2] = {a.heading, b.heading};
  T best = -side * static_cast<T>(4);
  for (uint8_t k = 0; k < 2; ++k) {
    const T c = sm::cos(heading[k]);
    const T s = sm::sin(heading[k]);
    const T axes[2][2] = {{c, s}, {-s, c}};
    for (uint8_t j = 0; j < 2; ++j) {
      const T nx = axes[j][0];
      const T ny = axes[j][1];
      const T d = sm::abs(dx * nx + dy * ny);
      const T g = d - detail::square_half_extent(h, a.heading, nx, ny) -
                  detail::square_half_extent(h, b.heading, nx, ny);
      best = sm::max(best, g);
    }
  }
  return best;
}

/// Smallest square_gap over all six block pairs of a chain whose blocks are
/// squares of side block_side (1 - clearance) [m]; > 0 iff no two overlap.
template <typename T>
T chain_min_gap(const AnchoredChain<T>& a, T block_side, T clearance) {
  const T side = block_side * (static_cast<T>(1) - clearance);
  T m = block_side * static_cast<T>(100);
  for (uint8_t i = 0; i < kModuleCount; ++i) {
    for (uint8_t j = static_cast<uint8_t>(i + 1); j < kModuleCount; ++j) {
      m = sm::min(m, square_gap(a.block[i], a.block[j], side));
    }
  }
  return m;
}

}  // namespace htetro
