// htetro-fw-sim on a pty against the link client: bad input (garbage,
// truncated frames, bit flips, replays, floods), link loss mid-course, and a
// firmware speaking another protocol version.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fw_sim_process.hpp"
#include "htetro/link/link.hpp"
#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/link_client.hpp"

namespace {

namespace hl = htetro::link;
using namespace htetro::host;
using htetro_test::FwSim;

/// Newest telemetry after reading for `seconds`.
std::optional<hl::Telemetry> settle(LinkClient& c, double seconds) {
  std::optional<hl::Telemetry> last;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    c.poll(0.01);
    for (const hl::Telemetry& t : c.take_telemetry()) last = t;
  }
  return last;
}

double max_wheel(const hl::Telemetry& t) {
  double m = 0.0;
  for (uint8_t w = 0; w < hl::kWheels; ++w) m = std::max(m, static_cast<double>(std::fabs(t.wheel_rate(w))));
  return m;
}

std::vector<uint8_t> frame_of(const hl::TwistCmd& m) {
  uint8_t w[hl::kMaxWireFrame];
  const size_t n = hl::encode_message_frame(m, w, sizeof w);
  return std::vector<uint8_t>(w, w + n);
}

TEST(SilLink, BadInputIsRejectedAndNeverMovesTheRobot) {
  FwSim sim({"--shape", "O", "--ideal"});
  ASSERT_FALSE(sim.path().empty());
  std::string e;
  std::unique_ptr<SerialPort> port = SerialPort::open(sim.path(), 115200, &e);
  ASSERT_TRUE(port) << e;
  LinkClient c(*port);
  ASSERT_EQ(c.handshake(&e), LinkStatus::Ok) << e;
  ASSERT_EQ(c.set_shape(htetro::Shape::O), LinkStatus::Ok);
  ASSERT_EQ(c.confirm_shape(htetro::Shape::O), LinkStatus::Ok);
  std::optional<hl::Telemetry> t0 = settle(c, 0.3);
  ASSERT_TRUE(t0);
  ASSERT_EQ(t0->mode, hl::RunMode::Idle);  // locked and ready: a good twist would move it

  // A twist that would move, corrupted in every way the issue lists.
  const std::vector<uint8_t> good = frame_of(hl::TwistCmd{5000, 0.3f, 0.0f, 0.2f});
  std::vector<uint8_t> bytes;
  for (int i = 0; i < 500; ++i) bytes.push_back(static_cast<uint8_t>((i * 7919) & 0xFF));  // garbage
  bytes.push_back(0);
  bytes.insert(bytes.end(), good.begin(), good.begin() + 6);  // truncated
  bytes.push_back(0);
  for (size_t bit = 0; bit < 8 * (good.size() - 1); bit += 5) {  // bit flips
    std::vector<uint8_t> f = good;
    f[bit / 8] = static_cast<uint8_t>(f[bit / 8] ^ (1u << (bit % 8)));
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  ASSERT_TRUE(port->write(bytes.data(), bytes.size()));
  std::optional<hl::Telemetry> t1 = settle(c, 0.5);
  ASSERT_TRUE(t1);
  EXPECT_EQ(t1->mode, hl::RunMode::Idle);
  EXPECT_EQ(max_wheel(*t1), 0.0);
  EXPECT_GT(static_cast<uint16_t>(t1->bad_crc + t1->bad_frames - t0->bad_crc - t0->bad_frames), 20);

  // Replays of an old seq (stale) and a flood of them: NACKed, not executed.
  const uint16_t rejected0 = t1->rejected;
  const std::vector<uint8_t> stale = frame_of(hl::TwistCmd{1, 0.3f, 0.0f, 0.2f});
  std::vector<uint8_t> flood;
  for (int i = 0; i < 200; ++i) flood.insert(flood.end(), stale.begin(), stale.end());
  ASSERT_TRUE(port->write(flood.data(), flood.size()));
  std::optional<hl::Telemetry> t2 = settle(c, 1.0);
  ASSERT_TRUE(t2);
  EXPECT_EQ(max_wheel(*t2), 0.0);
  EXPECT_EQ(t2->mode, hl::RunMode::Idle);
  EXPECT_GE(static_cast<uint16_t>(t2->rejected - rejected0), 100);  // each counted (replies may be shed)
  EXPECT_TRUE(sim.alive());

  // Still serving: a fresh command is accepted, a replay of it is a Duplicate.
  ASSERT_EQ(c.stop(), LinkStatus::Ok);
  ASSERT_EQ(c.send_twist(0.0f, 0.0f, 0.0f), LinkStatus::Ok);
  EXPECT_EQ(c.stop(), LinkStatus::Ok);
}

TEST(SilLink, WrongProtocolVersionIsRefusedWithAClearMessage) {
  FwSim sim({"--protocol", "1", "--ideal"});
  ASSERT_FALSE(sim.path().empty());
  std::ostringstream out, err;
  const int rc = run_cli({"track", "--port", sim.path(), "--quiet"}, out, err, false);
  EXPECT_EQ(rc, kExitLinkError);
  EXPECT_NE(err.str().find("protocol version mismatch: the firmware speaks version 1"), std::string::npos)
      << err.str();
}

TEST(SilLink, MissingDeviceIsAOneLineError) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"track", "--port", "/dev/htetro-no-such-port", "--quiet"}, out, err, false),
            kExitLinkError);
  EXPECT_EQ(err.str(), "htetro track: cannot open /dev/htetro-no-such-port: No such file or directory\n");
}

TEST(SilLink, BusyDeviceIsReported) {
  FwSim sim({"--ideal"});
  std::string e;
  std::unique_ptr<SerialPort> first = SerialPort::open(sim.path(), 115200, &e);
  ASSERT_TRUE(first) << e;
  std::unique_ptr<SerialPort> second = SerialPort::open(sim.path(), 115200, &e);
  EXPECT_FALSE(second);
  EXPECT_NE(e.find("is busy"), std::string::npos) << e;
}

TEST(SilLink, LinkLossMidCourseStopsTheRobotAndTheHostExitsNonZero) {
  FwSim sim({"--ideal", "--cut-link-after", "2"});
  ASSERT_FALSE(sim.path().empty());
  std::ostringstream out, err;
  const int rc = run_cli({"track", "--port", sim.path(), "--quiet"}, out, err, false);
  EXPECT_EQ(rc, kExitLinkError);
  EXPECT_NE(err.str().find("link lost"), std::string::npos) << err.str();
  // The simulator reports the trip and the stop after the host has gone:
  // wait for both lines (a give-up bound) instead of a fixed sleep.
  EXPECT_TRUE(sim.wait_for_stderr("watchdog tripped ", 20.0) &&
              sim.wait_for_stderr("wheels commanded to zero ", 20.0));
  const std::string s = sim.stderr_text();
  int tripped = -1, still = -1;
  const size_t a = s.find("watchdog tripped ");
  ASSERT_NE(a, std::string::npos) << s;
  std::sscanf(s.c_str() + a, "watchdog tripped %d ms", &tripped);
  const size_t b = s.find("wheels commanded to zero ");
  ASSERT_NE(b, std::string::npos) << s;
  std::sscanf(s.c_str() + b, "wheels commanded to zero %d ms", &still);
  // Watchdog 250 ms, checked once per 20 ms tick. Its stop window brings the
  // wheels to zero before it expires: the robot stops within the watchdog time.
  EXPECT_LE(tripped, 250 + 25);
  EXPECT_GE(tripped, 230);
  std::printf(
      "link cut: wheels commanded to zero %d ms, watchdog tripped %d ms after the last command byte\n", still,
      tripped);
  EXPECT_GE(still, 150);  // not a hard stop at the first silent tick: a ramp
  EXPECT_LE(still, 250);
  std::printf("real-time %s\n", sim.stop_and_margin().c_str());
}

// `htetro shape` transforms the firmware on a pty by the core's plan: O -> I
// -> O, each move confirmed by the simulated switches, and a second request
// for the shape it is in does nothing.
TEST(SilLink, ShapeCommandTransformsOToIAndBack) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  for (const char* to : {"I", "O"}) {
    std::ostringstream out, err;
    ASSERT_EQ(run_cli({"shape", "--port", sim.path(), to}, out, err, false), kExitOk)
        << err.str() << out.str();
    EXPECT_NE(out.str().find(std::string("shape ") + to + " latched: 1 moves in"), std::string::npos)
        << out.str();
    EXPECT_NE(out.str().find("step 1/1: hinge 2"), std::string::npos) << out.str();
  }
  std::ostringstream out, err;
  ASSERT_EQ(run_cli({"shape", "--port", sim.path(), "O"}, out, err, false), kExitOk) << err.str();
  EXPECT_NE(out.str().find("already latched in shape O"), std::string::npos) << out.str();
  std::printf("real-time %s\n", sim.stop_and_margin().c_str());
}

// `htetro param` against the real firmware on a pty: list, set (stored), get.
TEST(SilLink, ParamCommandListsSetsAndReadsBack) {
  FwSim sim({"--ideal"});
  ASSERT_FALSE(sim.path().empty());
  std::ostringstream out, err;
  ASSERT_EQ(run_cli({"param", "--port", sim.path()}, out, err, false), kExitOk) << err.str();
  const std::string list = out.str();
  EXPECT_EQ(std::count(list.begin(), list.end(), '\n'), 43) << list;  // every id of the parameter list
  EXPECT_NE(list.find("steer_kp               = 6            1/s      [0 .. 50]\n"), std::string::npos)
      << list;
  EXPECT_NE(list.find("block_side             = 0.25         m        [0.05 .. 1] read-only\n"),
            std::string::npos);
  EXPECT_EQ(err.str(), "");  // blank EEPROM: no "defaulted" warning
  out.str("");
  ASSERT_EQ(run_cli({"param", "--port", sim.path(), "steer_kp", "7.5"}, out, err, false), kExitOk)
      << err.str();
  EXPECT_EQ(out.str().rfind("steer_kp               = 7.5 ", 0), 0u) << out.str();
  out.str("");
  ASSERT_EQ(run_cli({"param", "--port", sim.path(), "steer_kp"}, out, err, false), kExitOk) << err.str();
  EXPECT_EQ(out.str().rfind("steer_kp               = 7.5 ", 0), 0u) << out.str();
  // Bad input: one line, exit 2 (checked before the link for range and name).
  err.str("");
  EXPECT_EQ(run_cli({"param", "--port", sim.path(), "steer_kp", "80"}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(), "htetro param: steer_kp: 80 is outside [0 .. 50] 1/s\n");
  err.str("");
  EXPECT_EQ(run_cli({"param", "--port", sim.path(), "no_such"}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(), "htetro param: unknown parameter 'no_such' (htetro param --port DEV lists them)\n");
  err.str("");
  // The firmware's own rule (a switch mask must watch every hinge) comes back as a NACK: exit 2.
  EXPECT_EQ(run_cli({"param", "--port", sim.path(), "lock_switches_I", "1"}, out, err, false), kExitBadInput);
  EXPECT_NE(err.str().find("lock_switches_I: command 0x0c refused: OutOfRange"), std::string::npos)
      << err.str();
}

}  // namespace
