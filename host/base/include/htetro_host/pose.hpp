// Poses as the tracker and the robots exchange them: world frame, SI units.
#pragma once

namespace htetro::host {

struct Pose2 {
  double x = 0.0;      ///< [m], world
  double y = 0.0;      ///< [m], world
  double theta = 0.0;  ///< yaw [rad], CCW
};

/// A pose as the tracker receives it.
struct PoseMeasurement {
  double stamp = 0.0;  ///< time the pose was taken [s] (arrives latency later)
  Pose2 pose;
};

}  // namespace htetro::host
