// Receives the ground truth a simulator publishes (--truth-port): the poses
// `htetro track --truth udp:PORT` reads, through the same UdpPoseInput.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "htetro_host/pose_input.hpp"

namespace htetro_test {

class TruthReceiver {
 public:
  TruthReceiver() {
    htetro::host::UdpPoseConfig c;
    c.port = 0;            // any free port
    c.max_future_s = 1e9;  // simulated time is not the host's clock
    in_ = std::make_unique<htetro::host::UdpPoseInput>(c);
  }
  bool ok() const { return in_->ok(); }
  int port() const { return in_->bound_port(); }
  /// Poses received and accepted so far, including those a newer one
  /// replaced before a poll took it (UdpPoseInput::take gives the newest).
  long received() const { return in_->accepted(); }
  /// Every pose received within `seconds` of wall time (polled every 2 ms;
  /// a tick is 20 ms, so none is missed). Stamps are moved onto the
  /// receiver's clock as track does (a constant offset, pose_input.hpp).
  std::vector<htetro::host::PoseMeasurement> collect(double seconds) {
    return collect_count(static_cast<size_t>(-1), seconds);
  }
  /// Poses until `count` have come, polled as collect() does; fewer only
  /// after `give_up_s` of wall time (a bound, not a rate claim: a loaded
  /// machine runs the simulator behind the wall clock, so a fixed window
  /// holds fewer ticks).
  std::vector<htetro::host::PoseMeasurement> collect_count(size_t count, double give_up_s) {
    std::vector<htetro::host::PoseMeasurement> out;
    const auto t0 = std::chrono::steady_clock::now();
    const auto until = t0 + std::chrono::duration<double>(give_up_s);
    while (out.size() < count && std::chrono::steady_clock::now() < until) {
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (auto p = in_->take(now)) out.push_back(*p);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return out;
  }

 private:
  std::unique_ptr<htetro::host::UdpPoseInput> in_;
};

/// The stream a simulator publishes: at least `min_count` poses, stamps
/// increasing, one per 20 ms tick of simulated time on average.
inline void expect_one_pose_per_tick(const std::vector<htetro::host::PoseMeasurement>& poses,
                                     size_t min_count) {
  ASSERT_GE(poses.size(), min_count);
  for (size_t i = 1; i < poses.size(); ++i) EXPECT_GT(poses[i].stamp, poses[i - 1].stamp) << i;
  EXPECT_NEAR((poses.back().stamp - poses.front().stamp) / static_cast<double>(poses.size() - 1), 0.02,
              0.002);
}

}  // namespace htetro_test
