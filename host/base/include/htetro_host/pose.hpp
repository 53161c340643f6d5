// Poses as the tracker and the robots exchange them: world frame, SI units.
// The pose type and its helpers are the core's (htetro/pose.hpp).
#pragma once

#include "htetro/pose.hpp"

namespace htetro::host {

using Pose2 = htetro::Pose2<double>;

/// A pose as the tracker receives it.
struct PoseMeasurement {
  double stamp = 0.0;  ///< time the pose was taken [s] (arrives latency later)
  Pose2 pose;
};

}  // namespace htetro::host
