// The seven hTetro shapes and their geometry, computed from the hinge chain
// (docs/kinematics.md, "Shapes from the hinge chain"; erratum E5: the
// paper's Table II is not used).
//
// Chain model, block side l: lay the chain out as I along +x with block k
// centred at (k l, 0). Hinge k joins blocks k and k+1 at the upper corner of
// their shared edge; hinge angle h_k rotates blocks k+1..4 about hinge k
// (counter-clockwise positive). The body frame F_b has its origin at the
// centroid of the four steering axes and the axes of block 2's chassis.
#pragma once

#include <stdint.h>

#include "htetro/scalar_math.hpp"

namespace htetro {

/// The seven shapes in the paper's order (Fig. 1c).
enum class Shape : uint8_t { I = 0, L = 1, Z = 2, O = 3, T = 4, S = 5, J = 6 };

constexpr uint8_t kShapeCount = 7;
constexpr uint8_t kModuleCount = 4;

/// One-letter name of a shape, e.g. 'O'.
inline char shape_letter(Shape s) {
  const char letters[kShapeCount] = {'I', 'L', 'Z', 'O', 'T', 'S', 'J'};
  const uint8_t i = static_cast<uint8_t>(s);
  return i < kShapeCount ? letters[i] : '?';
}

/// Parses 'I','L','Z','O','T','S','J' (either case). Returns false on anything else.
inline bool shape_from_letter(char c, Shape* out) {
  const char up = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  for (uint8_t i = 0; i < kShapeCount; ++i) {
    if (shape_letter(static_cast<Shape>(i)) == up) {
      *out = static_cast<Shape>(i);
      return true;
    }
  }
  return false;
}

/// Hinge angles (h1, h2, h3) of a shape [deg], multiples of 90.
struct HingeAnglesDeg {
  int16_t h[3];
};

inline HingeAnglesDeg hinge_angles_deg(Shape s) {
  switch (s) {
    case Shape::I:
      return {{0, 0, 0}};
    case Shape::L:
      return {{0, 0, 180}};
    case Shape::Z:
      return {{180, 90, 0}};
    case Shape::O:
      return {{0, 180, 0}};
    case Shape::T:
      return {{90, 90, 180}};
    case Shape::S:
      return {{0, 90, 180}};
    case Shape::J:
      return {{180, 0, 0}};
  }
  return {{0, 0, 0}};
}

template <typename T>
struct Vec2 {
  T x;
  T y;
};

/// Geometry of one shape in the body frame F_b.
template <typename T>
struct ShapeGeometry {
  Shape shape;
  Vec2<T> axis[kModuleCount];  ///< steering-axis position (x_i, y_i) of module i [m]
  T alpha[kModuleCount];       ///< chassis offset of block i relative to block 2, in (-pi, pi] [rad]
};

/// Computes the geometry of a chain with arbitrary hinge angles h[3] [rad].
/// Block centres are rotated about the (moving) hinge points, then expressed
/// in block 2's frame about the centroid.
template <typename T>
ShapeGeometry<T> chain_geometry(const T hinge_rad[3], T block_side) {
  const T half = static_cast<T>(0.5);
  Vec2<T> centre[kModuleCount];
  Vec2<T> hinge[3];
  T heading[kModuleCount];
  for (uint8_t k = 0; k < kModuleCount; ++k) {
    centre[k] = {static_cast<T>(k + 1), static_cast<T>(0)};
    heading[k] = static_cast<T>(0);
  }
  for (uint8_t k = 0; k < 3; ++k) hinge[k] = {static_cast<T>(k + 1) + half, half};

  for (uint8_t k = 0; k < 3; ++k) {
    const T c = sm::cos(hinge_rad[k]);
    const T s = sm::sin(hinge_rad[k]);
    const Vec2<T> pivot = hinge[k];
    // Rotate blocks k+1.. (0-based k+1..3) and the hinges beyond k.
    for (uint8_t b = static_cast<uint8_t>(k + 1); b < kModuleCount; ++b) {
      const T dx = centre[b].x - pivot.x;
      const T dy = centre[b].y - pivot.y;
      centre[b] = {pivot.x + c * dx - s * dy, pivot.y + s * dx + c * dy};
      heading[b] += hinge_rad[k];
    }
    for (uint8_t j = static_cast<uint8_t>(k + 1); j < 3; ++j) {
      const T dx = hinge[j].x - pivot.x;
      const T dy = hinge[j].y - pivot.y;
      hinge[j] = {pivot.x + c * dx - s * dy, pivot.y + s * dx + c * dy};
    }
  }

  Vec2<T> mean = {static_cast<T>(0), static_cast<T>(0)};
  for (uint8_t k = 0; k < kModuleCount; ++k) {
    mean.x += centre[k].x / static_cast<T>(kModuleCount);
    mean.y += centre[k].y / static_cast<T>(kModuleCount);
  }
  // Express in block 2's axes: rotate by -heading[1].
  const T c2 = sm::cos(heading[1]);
  const T s2 = sm::sin(heading[1]);
  ShapeGeometry<T> g;
  g.shape = Shape::I;
  for (uint8_t k = 0; k < kModuleCount; ++k) {
    const T dx = centre[k].x - mean.x;
    const T dy = centre[k].y - mean.y;
    g.axis[k] = {block_side * (c2 * dx + s2 * dy), block_side * (-s2 * dx + c2 * dy)};
    g.alpha[k] = sm::wrap_pi(heading[k] - heading[1]);
  }
  return g;
}

/// Geometry of one of the seven named shapes.
template <typename T>
ShapeGeometry<T> shape_geometry(Shape s, T block_side) {
  const HingeAnglesDeg h = hinge_angles_deg(s);
  const T rad[3] = {sm::deg(static_cast<T>(h.h[0])), sm::deg(static_cast<T>(h.h[1])),
                    sm::deg(static_cast<T>(h.h[2]))};
  ShapeGeometry<T> g = chain_geometry(rad, block_side);
  g.shape = s;
  return g;
}

/// L(M, gamma) of section III-A: the distance between the two extreme
/// modules measured across the driving direction gamma [rad] (perpendicular
/// to it) [m].
template <typename T>
T lateral_span(const ShapeGeometry<T>& g, T gamma) {
  const T nx = -sm::sin(gamma);
  const T ny = sm::cos(gamma);
  T lo = g.axis[0].x * nx + g.axis[0].y * ny;
  T hi = lo;
  for (uint8_t k = 1; k < kModuleCount; ++k) {
    const T p = g.axis[k].x * nx + g.axis[k].y * ny;
    lo = sm::min(lo, p);
    hi = sm::max(hi, p);
  }
  return hi - lo;
}

}  // namespace htetro
