// UdpPoseInput's trust rules (pose_input.hpp) on loopback sockets.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "../support/tolerances.hpp"
#include "htetro_host/pose_input.hpp"

using namespace htetro::host;

namespace {

/// A loopback UDP socket bound to an ephemeral port.
struct Sender {
  Sender() {
    fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t n = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    port = ntohs(a.sin_port);
  }
  ~Sender() { ::close(fd); }
  void send(int to, const std::string& text) const {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(to));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::sendto(fd, text.data(), text.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
  }
  std::string endpoint() const { return "127.0.0.1:" + std::to_string(port); }
  int fd;
  int port;
};

std::optional<PoseMeasurement> take_soon(UdpPoseInput& in, double now) {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return in.take(now);
}

TEST(UdpPoseInput, BindsToLoopbackByDefaultAndRefusesABadBindAddress) {
  UdpPoseConfig c;
  UdpPoseInput in(c);
  ASSERT_TRUE(in.ok()) << in.error();
  EXPECT_GT(in.bound_port(), 0);
  EXPECT_EQ(in.bound_address(), "127.0.0.1");
  c.bind_address = "localhost:9";
  UdpPoseInput bad(c);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.error(), "--pose-bind 'localhost:9' is not an IPv4 address");
  UdpPoseConfig s;
  s.sender = "127.0.0.1:80abc";
  UdpPoseInput bad_sender(s);
  EXPECT_FALSE(bad_sender.ok());
  EXPECT_EQ(bad_sender.error(), "--pose-sender '127.0.0.1:80abc' is not ADDR:PORT");
}

TEST(UdpPoseInput, OnlyTheConfiguredSenderIsAcceptedEvenIfAnotherSendsFirst) {
  Sender good, spoof;
  std::ostringstream warnings;
  UdpPoseConfig c;
  c.sender = good.endpoint();
  c.warnings = &warnings;
  UdpPoseInput in(c);
  ASSERT_TRUE(in.ok()) << in.error();
  spoof.send(in.bound_port(), "1 5 5 0\n");
  spoof.send(in.bound_port(), "2 5 5 0\n");
  EXPECT_FALSE(take_soon(in, 10.0));
  good.send(in.bound_port(), "1 0.5 0 0\n");
  const std::optional<PoseMeasurement> p = take_soon(in, 10.0);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->pose.x, 0.5);
  EXPECT_EQ(in.rejections().other_sender, 2);
  // One warning for the other sender, however often it sends.
  EXPECT_EQ(warnings.str(), "pose input: ignoring poses from " + spoof.endpoint() + " (accepting only " +
                                good.endpoint() + ")\n");
}

TEST(UdpPoseInput, AFarFutureStampIsRefusedAndDoesNotPoisonTheClock) {
  Sender good;
  UdpPoseInput in(UdpPoseConfig{});
  ASSERT_TRUE(in.ok());
  good.send(in.bound_port(), "100.0 0 0 0\n");
  std::optional<PoseMeasurement> p = take_soon(in, 5.0);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->stamp, 5.0, htetro_test::kDoubleAccumulated);
  good.send(in.bound_port(), "1000.0 0 0 0\n");  // 900 s ahead
  EXPECT_FALSE(take_soon(in, 5.1));
  EXPECT_EQ(in.rejections().far_future, 1);
  good.send(in.bound_port(), "100.2 0 0 0\n");
  p = take_soon(in, 5.25);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->stamp, 5.2, htetro_test::kDoubleAccumulated);  // the offset is still the good one
  good.send(in.bound_port(), "100.1 0 0 0\n100.2 0 0 0\n");     // backwards, then equal
  EXPECT_FALSE(take_soon(in, 5.3));
  EXPECT_EQ(in.rejections().non_monotonic, 2);
  good.send(in.bound_port(), "100.3 inf 0 0\n100.3 1 0\n100.3 1 0 0x\n");
  EXPECT_FALSE(take_soon(in, 5.4));
  EXPECT_EQ(in.rejections().non_finite, 1);
  EXPECT_EQ(in.rejections().malformed, 2);
}

TEST(PoseJumpGate, RefusesPosesFarFromThePrediction) {
  const Pose2 predicted{1.0, 2.0, 3.0};
  EXPECT_TRUE(pose_jump_ok(predicted, {1.3, 2.3, 3.0}, 0.5, 0.52));
  EXPECT_FALSE(pose_jump_ok(predicted, {1.4, 2.4, 3.0}, 0.5, 0.52));
  EXPECT_TRUE(pose_jump_ok(predicted, {1.0, 2.0, -3.0}, 0.5, 0.52));  // across +-pi: 0.28 rad
  EXPECT_FALSE(pose_jump_ok(predicted, {1.0, 2.0, 2.4}, 0.5, 0.52));
}

}  // namespace
