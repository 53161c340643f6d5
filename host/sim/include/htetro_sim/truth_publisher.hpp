// Ground truth for `htetro track --truth udp:PORT`: the plant's true pose,
// one UDP datagram to 127.0.0.1:PORT per control tick, as one line
// "t x y theta\n" (simulated time [s], position [m], heading [rad]; the
// localiser's format, htetro_host/pose_input.hpp). Used by htetro-fw-sim and
// htetro-avr-sim (--truth-port PORT). Sending never blocks; a datagram
// nobody receives is dropped by the kernel.
#pragma once

#include <string>

#include "htetro_host/pose.hpp"

namespace htetro::sim {

class TruthPublisher {
 public:
  static constexpr double kPeriod = 0.02;  ///< one pose per 20 ms tick [s]

  /// A publisher to 127.0.0.1:port (1..65535); ok() false with error() when
  /// no socket could be made.
  explicit TruthPublisher(int port);
  ~TruthPublisher();
  TruthPublisher(const TruthPublisher&) = delete;
  TruthPublisher& operator=(const TruthPublisher&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }
  /// Sends `pose` at simulated time t [s] once a period has passed since the
  /// last one sent (call it every simulation step).
  void update(double t, const host::Pose2& pose);
  long sent() const { return sent_; }

 private:
  int fd_ = -1;
  int port_ = 0;
  double next_ = -1.0;  ///< < 0: nothing sent yet
  long sent_ = 0;
  std::string error_;
};

}  // namespace htetro::sim
