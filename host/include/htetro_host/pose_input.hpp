// External pose input: UDP datagrams on 127.0.0.1:port, each one or more
// lines "t x y theta" (t [s] in the sender's clock, x y [m], theta [rad]),
// e.g. from a SLAM or LIDAR localiser. The sender's clock is mapped onto the
// host's by the smallest (arrival - t) seen, i.e. the least-delayed sample
// is taken as instantaneous.
#pragma once

#include <optional>
#include <string>

#include "htetro_host/pose.hpp"

namespace htetro::host {

class UdpPoseInput {
 public:
  /// Binds 127.0.0.1:port; ok() false and error() set on failure.
  explicit UdpPoseInput(int port);
  ~UdpPoseInput();
  UdpPoseInput(const UdpPoseInput&) = delete;
  UdpPoseInput& operator=(const UdpPoseInput&) = delete;
  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }
  /// Newest pose received since the last call (non-blocking); now = host time [s].
  std::optional<PoseMeasurement> take(double now);
  long bad_lines() const { return bad_lines_; }

 private:
  int fd_ = -1;
  std::string error_;
  bool have_offset_ = false;
  double offset_ = 0.0;
  long bad_lines_ = 0;
};

/// Parses one "t x y theta" line; false for anything else (non-finite too).
bool parse_pose_line(const std::string& line, PoseMeasurement* out);

}  // namespace htetro::host
