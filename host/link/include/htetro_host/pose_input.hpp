// External pose input: UDP datagrams, each one or more lines "t x y theta"
// (t [s] in the sender's clock, x y [m], theta [rad]), e.g. from a SLAM or
// LIDAR localiser. The sender's clock is mapped onto the host's by the
// smallest (arrival - t) seen, i.e. the least-delayed sample is taken as
// instantaneous.
//
// Trust rules (what a pose must pass to reach the tracker):
//   - the socket binds to 127.0.0.1 unless another bind address is given;
//   - one sender: the configured ADDR:PORT, or else the first that sends a
//     well-formed line; datagrams from any other are dropped (one warning per
//     other sender);
//   - the line parses as four finite numbers;
//   - its stamp is later than the last accepted stamp (strictly monotonic);
//   - mapped onto the host clock it is at most max_future_s ahead of now
//     (a far-future stamp is refused and does not move the clock offset);
//   - the caller may gate it against its own prediction (pose_jump_ok).
// Every refusal is counted by kind (PoseRejections).
#pragma once

#include <netinet/in.h>

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "htetro_host/pose.hpp"

namespace htetro::host {

struct PoseRejections {
  long malformed = 0;      ///< not four numbers
  long non_finite = 0;     ///< NaN or infinite
  long other_sender = 0;   ///< datagrams from a sender that is not the accepted one
  long non_monotonic = 0;  ///< stamp not later than the last accepted one
  long far_future = 0;     ///< stamp too far ahead of the host clock
  long jump = 0;           ///< too far from the prediction (counted by the caller)
  long total() const { return malformed + non_finite + other_sender + non_monotonic + far_future + jump; }
};

/// "malformed 0, non-finite 0, ..." for the summary.
std::string rejection_text(const PoseRejections& r);

struct UdpPoseConfig {
  int port = 0;
  std::string bind_address = "127.0.0.1";  ///< IPv4 dotted quad
  std::string sender;                      ///< "ADDR:PORT"; empty: the first sender is accepted
  double max_future_s = 1.0;               ///< refuse stamps this far ahead of the host clock [s]
  std::ostream* warnings = nullptr;        ///< one line per other sender (first time), optional
};

/// Parses "A.B.C.D:PORT"; false for anything else.
bool parse_ipv4_endpoint(const std::string& text, sockaddr_in* out);

class UdpPoseInput {
 public:
  /// Binds bind_address:port; ok() false and error() set on failure.
  explicit UdpPoseInput(const UdpPoseConfig& config);
  ~UdpPoseInput();
  UdpPoseInput(const UdpPoseInput&) = delete;
  UdpPoseInput& operator=(const UdpPoseInput&) = delete;
  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }
  /// Newest accepted pose received since the last call (non-blocking); now = host time [s].
  std::optional<PoseMeasurement> take(double now);
  /// The bound port (useful with port 0 in tests).
  int bound_port() const;
  /// The bound address, dotted quad ("" when not bound).
  std::string bound_address() const;
  long accepted() const { return accepted_; }
  const PoseRejections& rejections() const { return rejections_; }
  /// For the caller's jump gate.
  void count_jump() { ++rejections_.jump; }
  long bad_lines() const { return rejections_.malformed + rejections_.non_finite; }

 private:
  void take_line(const std::string& line, double now, std::optional<PoseMeasurement>* newest);
  bool sender_allowed(const sockaddr_in& from);

  UdpPoseConfig config_;
  int fd_ = -1;
  std::string error_;
  bool have_sender_ = false;
  sockaddr_in sender_{};
  std::vector<sockaddr_in> warned_;  ///< other senders already warned about (capped)
  bool have_offset_ = false;
  double offset_ = 0.0;
  bool have_stamp_ = false;
  double last_stamp_ = 0.0;  ///< sender clock [s]
  long accepted_ = 0;
  PoseRejections rejections_;
};

enum class PoseLine : unsigned char { Ok, Malformed, NonFinite };

/// Parses one "t x y theta" line.
PoseLine parse_pose_line(const std::string& line, PoseMeasurement* out);

/// The jump gate: true when measured is within max_m and max_rad of predicted.
bool pose_jump_ok(const Pose2& predicted, const Pose2& measured, double max_m, double max_rad);

}  // namespace htetro::host
