// One firmware, proven: the in-process simulator (`htetro sim`: fw::Firmware
// driven through its command interface, as SimRobot does) and htetro-fw-sim
// (the same fw::Firmware behind fw::LinkServer, driven by link frames) send
// the same wheel commands, tick by tick, for the same plant and the same
// command sequence. Both run on the SITL board (host/sim).
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <vector>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "htetro/link/link.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace hl = htetro::link;
namespace fw = htetro::fw;
using htetro::Shape;

namespace {

/// The host end of the link as a firmware ByteStream: bytes queued by the
/// test arrive at the firmware; what it sends is dropped (telemetry).
class HostLink final : public fw::hal::ByteStream {
 public:
  uint8_t write(const uint8_t*, uint8_t n) override { return n; }
  uint8_t tx_free() const override { return 255; }
  uint8_t available() const override { return static_cast<uint8_t>(rx.size() > 255 ? 255 : rx.size()); }
  int16_t read() override {
    if (rx.empty()) return -1;
    const uint8_t b = rx.front();
    rx.pop_front();
    return b;
  }
  template <typename M>
  void send(const M& m) {
    uint8_t wire[hl::kMaxWireFrame];
    const size_t n = hl::encode_message_frame(m, wire, sizeof wire);
    rx.insert(rx.end(), wire, wire + n);
  }
  std::deque<uint8_t> rx;
};

/// One command of the shared sequence, at robot time t [s].
struct Step {
  double t;
  enum Kind { Confirm, Twist, Stop } kind;
  float vx, vy, omega;
};

struct Rig {
  explicit Rig(bool through_link)
      : board(Shape::O, htetro::RobotParams<double>(), htetro::host::SimConfig::disturbed(),
              htetro::host::Pose2{}),
        firmware(board.hal(through_link ? &host : nullptr), board.encoder()),
        server(firmware, host),
        link(through_link) {
    firmware.begin();
    if (link) host.send(hl::HelloCmd{seq++, hl::kProtocolVersion});
  }
  void apply(const Step& s) {
    if (!link) {
      if (s.kind == Step::Confirm) {
        firmware.set_active_shape(Shape::O);
        firmware.confirm_shape(Shape::O);
      } else if (s.kind == Step::Twist) {
        firmware.set_twist({s.vx, s.vy, s.omega});
      } else {
        firmware.stop();
      }
      return;
    }
    if (s.kind == Step::Confirm) host.send(hl::ConfirmShapeCmd{seq++, Shape::O});
    if (s.kind == Step::Twist) host.send(hl::TwistCmd{seq++, s.vx, s.vy, s.omega});
    if (s.kind == Step::Stop) host.send(hl::StopCmd{seq++});
  }
  /// One 1 ms physics step and the main-loop passes (as htetro-fw-sim).
  void step() {
    board.advance(1e-3);
    for (int k = 0; k < 2; ++k) {
      // Frames are handled before the firmware's pass; LinkServer::poll
      // handles one frame a call, and two can arrive in one millisecond
      // (the twist resent at ~4.5 s and the Stop).
      if (link) {
        server.poll();
        server.poll();
      }
      firmware.poll();
    }
  }
  htetro::sim::SitlBoard board;
  HostLink host;
  fw::Firmware firmware;
  fw::LinkServer server;
  bool link;
  uint16_t seq = 1;
};

}  // namespace

TEST(OneFirmware, CommandInterfaceAndLinkServerSendTheSameWheelCommands) {
  // Lock O, then drive: straight, a turn, sideways, stop (twist resent
  // every 100 ms like the host does).
  std::vector<Step> steps = {{0.05, Step::Confirm, 0, 0, 0}};
  for (double t = 0.5; t < 2.0; t += 0.1) steps.push_back({t, Step::Twist, 0.15f, 0.0f, 0.0f});
  for (double t = 2.0; t < 3.5; t += 0.1) steps.push_back({t, Step::Twist, 0.1f, 0.05f, 0.3f});
  for (double t = 3.5; t < 4.5; t += 0.1) steps.push_back({t, Step::Twist, 0.0f, 0.12f, 0.0f});
  steps.push_back({4.5, Step::Stop, 0, 0, 0});
  Rig direct(false), linked(true);
  size_t next = 0;
  uint32_t ticks_compared = 0, moving_ticks = 0;
  uint32_t last_tick = 0;
  for (int ms = 1; ms <= 5200; ++ms) {
    const double t = ms * 1e-3;
    while (next < steps.size() && steps[next].t <= t) {
      direct.apply(steps[next]);
      linked.apply(steps[next]);
      ++next;
    }
    direct.step();
    linked.step();
    ASSERT_EQ(direct.firmware.tick_count(), linked.firmware.tick_count()) << "t = " << t;
    if (direct.firmware.tick_count() == last_tick) continue;
    last_tick = direct.firmware.tick_count();
    ++ticks_compared;
    bool moving = false;
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(direct.firmware.output().left[i], linked.firmware.output().left[i]) << "tick " << last_tick;
      ASSERT_EQ(direct.firmware.output().right[i], linked.firmware.output().right[i]) << "tick " << last_tick;
      moving = moving || direct.firmware.output().left[i] != 0.0f;
    }
    if (moving) ++moving_ticks;
  }
  EXPECT_EQ(direct.firmware.faults(), 0);
  EXPECT_EQ(linked.firmware.faults(), 0);
  EXPECT_GE(ticks_compared, 250u);
  EXPECT_GE(moving_ticks, 150u) << "the comparison must cover motion, not only rest";
  // And the two plants, driven by those commands, end in the same place.
  EXPECT_DOUBLE_EQ(direct.board.devices().plant().pose().x, linked.board.devices().plant().pose().x);
  EXPECT_DOUBLE_EQ(direct.board.devices().plant().pose().y, linked.board.devices().plant().pose().y);
  EXPECT_GT(std::hypot(direct.board.devices().plant().pose().x, direct.board.devices().plant().pose().y),
            0.2);
}
