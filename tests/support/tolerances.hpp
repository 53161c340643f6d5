// Named tolerances of the test suites (EXPECT_NEAR, ASSERT_NEAR, ASSERT_LE on
// an error): what a comparison allows and why, instead of a bare number.
//
// Each value is absolute, in the unit of the quantity compared (SI: m, rad,
// s, m/s, rad/s, or none), and is meant for quantities of order 0.01 to 100.
// None of them is a physical accuracy: each is a bound on arithmetic error
// only, so a modelling or logic error (a wrong sign, a missing term, an
// off-by-one tick) is always orders of magnitude larger. A test that needs a
// physical bound (a tracking error, a quantisation step, a rate limit) writes
// that bound down where it is used, with its own reason.
#pragma once

namespace htetro_test {

/// A value the test computes exactly in float arithmetic (a handful of float
/// operations on exact inputs) compared with the double it approximates.
/// float's epsilon is 1.19e-7; 1e-6 is about 8 float ulps at 1.
constexpr double kFloatRoundoff = 1e-6;

/// A double result one or two roundings away from the value it is compared
/// with (the same few operations in a different order, a product that is
/// exact but for its last bit). double's epsilon is 2.2e-16.
constexpr double kDoubleOneRounding = 1e-15;

/// The same closed-form double result reached two ways (a formula against
/// its inverse, a transform against the hand-written value, a kinematic
/// identity): a few dozen double operations. double's epsilon is 2.2e-16;
/// 1e-12 leaves three to four orders of headroom for the operation count
/// and for magnitudes up to ~100.
constexpr double kDoubleRoundoff = 1e-12;

/// A double result after many operations: a time or pose summed tick by
/// tick over thousands of steps, an integration loop, an iterative solver,
/// values round-tripped through a time stamp. A thousand times
/// kDoubleRoundoff, still a nanometre, a nanoradian, a nanosecond.
constexpr double kDoubleAccumulated = 1e-9;

}  // namespace htetro_test
