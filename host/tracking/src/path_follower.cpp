#include "htetro_host/path_follower.hpp"

#include <algorithm>

#include "htetro_host/continuous_follower.hpp"
#include "htetro_host/tracker.hpp"

namespace htetro::host {

htetro::Vec2<double> cross_track_error(const Segment& s, double x, double y) {
  const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
  const double l2 = dx * dx + dy * dy;
  double u = 0.0;
  if (l2 > 0.0) u = std::clamp(((x - s.a.x) * dx + (y - s.a.y) * dy) / l2, 0.0, 1.0);
  return {x - (s.a.x + u * dx), y - (s.a.y + u * dy)};
}

void FollowerBase::hold(double now) {
  pose_.sent(now, htetro::BodyTwist<double>{0.0, 0.0, 0.0});
}

void FollowerBase::resume(double held_since, double now) {
  if (now > held_since) phase_start_ += now - held_since;
}

const Pose2& FollowerBase::update_estimate(const PoseMeasurement& pose, double now,
                                           const ModuleTelemetry* telemetry, const TrackerConfig& config) {
  pose_.update(pose, now);
  if (phase_ == TrackerPhase::Align &&
      modules_aligned(telemetry, phase_start_, now, config, align_tolerance_)) {
    phase_ = TrackerPhase::Track;
    phase_start_ = now;
  }
  return pose_.estimate();
}

std::unique_ptr<PathFollower> make_path_follower(const Course& course, const Pose2& start,
                                                 htetro::Shape shape,
                                                 const htetro::RobotParams<double>& params,
                                                 const TrackerConfig& config) {
  if (config.follower == 1) return std::make_unique<ContinuousFollower>(course, start, shape, params, config);
  return std::make_unique<WaypointTracker>(course, start, shape, params, config);
}

bool parse_follower_name(const std::string& s, int* out) {
  if (s == "segments") return *out = 0, true;
  if (s == "continuous") return *out = 1, true;
  return false;
}

const char* follower_name(int follower) {
  return follower == 1 ? "continuous" : "segments";
}

}  // namespace htetro::host
