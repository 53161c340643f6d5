// The firmware built without the ICR-path mode (HTETRO_FW_ICR_PATH = 0, the
// AVR image's default; app/icr_path_tick.hpp), on the native fakes: the
// link's SetParam of transient_mode = icr-path is refused with OutOfRange
// and changes nothing, the robot still drives
// in the paper's lambda mode, and a stored parameter block holding
// icr-path falls back to the defaults as any refused stored value does.
// Compiled against its own copy of the firmware sources with the define 0
// (tests/firmware/CMakeLists.txt, fw_without_icr_path_test).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "app/param_store.hpp"
#include "fake_encoders.hpp"
#include "fake_hal.hpp"
#include "htetro/link/link.hpp"
#include "htetro_sim/roboclaw_model.hpp"

#if HTETRO_FW_ICR_PATH
#error "this suite tests the firmware built without the ICR-path mode"
#endif

namespace {

using namespace htetro;
using namespace htetro::fw;
namespace hl = htetro::link;

constexpr uint8_t kTransientModeId = static_cast<uint8_t>(ParamId::TransientMode);

/// The tick source the tests fire by hand (pending ticks, 20 ms period).
class ManualTicks final : public hal::TickSource {
 public:
  uint8_t take_ticks() override {
    const uint8_t n = pending;
    pending = 0;
    return n;
  }
  uint32_t period_us() const override { return 20000; }
  uint8_t pending = 0;
};

class FirmwareWithoutIcrPath : public ::testing::Test {
 protected:
  FirmwareWithoutIcrPath() {
    line0.add_unit(0x80);
    line0.add_unit(0x81);
    line1.add_unit(0x82);
    line1.add_unit(0x83);
    store_calibration(storage, identity_calibration());
    clock.now_us = 1000000;
  }
  /// A fresh firmware and link server on the same fakes (same EEPROM): a reset.
  void boot() {
    server.reset();
    firmware.reset(new Booted(hal_, encoder));
    server.reset(new LinkServer(*firmware, host));
    firmware->begin();
  }
  /// One 20 ms tick: polls every 1 ms (the server with it), then the tick fires.
  void tick() {
    for (int i = 0; i < 20; ++i) {
      clock.advance_us(1000);
      firmware->poll();
      server->poll();
    }
    ticks.pending = 1;
    firmware->poll();
    server->poll();
  }
  template <typename M>
  void send(const M& m) {
    uint8_t wire[hl::kMaxWireFrame];
    const size_t n = hl::encode_message_frame(m, wire, sizeof wire);
    host.push_rx(std::vector<uint8_t>(wire, wire + n));
  }
  /// The replies of type t the server sent since the last call.
  std::vector<hl::Reply> replies(hl::MsgType t) {
    std::vector<hl::Reply> out;
    for (uint8_t b : host.tx) {
      if (decoder.feed(b) != hl::FrameStatus::Frame) continue;
      hl::Reply r;
      EXPECT_TRUE(hl::parse_reply(decoder.payload(), decoder.payload_size(), &r).ok());
      if (r.type == t) out.push_back(r);
    }
    host.tx.clear();
    return out;
  }
  float transient_mode() {
    float v = -1.0f;
    EXPECT_EQ(firmware->get_param(ParamId::TransientMode, &v), hl::Error::Ok);
    return v;
  }
  bool module_driving(uint8_t module) {
    const sim::RoboClawLine::Unit& u = (module < 2 ? line0 : line1).unit(static_cast<uint8_t>(0x80 + module));
    return u.speed_m1 != 0 && u.speed_m2 != 0;
  }

  // fw::Firmware has virtual functions and no virtual destructor: owned as a final subclass.
  struct Booted final : Firmware {
    using Firmware::Firmware;
  };

  sim::RoboClawLine line0, line1;
  fake::ByteStream host;
  fake::Spi spi;
  fake::Magnets magnets;
  fake::Switches switches;
  fake::Clock clock;
  ManualTicks ticks;
  fake::Storage storage;
  fake::System sys;
  fake::Encoder encoder;
  hal::Hal hal_{{&line0, &line1}, &host, &spi, &magnets, &switches, &clock, &ticks, &storage, &sys};
  std::unique_ptr<Booted> firmware;
  std::unique_ptr<LinkServer> server;
  hl::FrameDecoder decoder;
};

TEST_F(FirmwareWithoutIcrPath, TheControllerHasNoIcrPathTick) {
  EXPECT_FALSE(IcrPathTick::kBuilt);
}

TEST_F(FirmwareWithoutIcrPath, SetParamIcrPathIsRefusedAndTheRobotDrivesInLambdaMode) {
  boot();
  send(hl::HelloCmd{100, hl::kProtocolVersion});
  tick();
  ASSERT_EQ(replies(hl::MsgType::HelloReply).size(), 1u);
  send(hl::SetParamCmd{101, kTransientModeId, 1.0f});
  tick();
  const std::vector<hl::Reply> n = replies(hl::MsgType::Nack);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].nack.error, hl::Error::OutOfRange);
  EXPECT_EQ(n[0].nack.type, static_cast<uint8_t>(hl::MsgType::SetParam));
  EXPECT_EQ(transient_mode(), 0.0f);
  EXPECT_EQ(firmware->set_param(ParamId::TransientMode, 1.0f), hl::Error::OutOfRange);
  EXPECT_EQ(transient_mode(), 0.0f);
  // The lambda rule stays settable.
  EXPECT_EQ(firmware->set_param(ParamId::TransientMode, 0.0f), hl::Error::Ok);

  // Lock I and drive forward: the wheels turn, the core runs the paper's tick.
  switches.closed = firmware->config().lock.shape[static_cast<uint8_t>(Shape::I)].switches;
  tick();  // debounce
  ASSERT_EQ(firmware->set_active_shape(Shape::I), hl::Error::Ok);
  ASSERT_EQ(firmware->confirm_shape(Shape::I), hl::Error::Ok);
  tick();
  ASSERT_TRUE(firmware->lock().locked_in(Shape::I));
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(firmware->set_twist({0.2f, 0.0f, 0.0f}), hl::Error::Ok);
    tick();
  }
  for (uint8_t m = 0; m < kModuleCount; ++m) EXPECT_TRUE(module_driving(m)) << "module " << int(m);
  hl::Telemetry t;
  firmware->telemetry(&t);
  EXPECT_EQ(t.faults, 0u);
  EXPECT_NE(t.transient, static_cast<uint8_t>(TransientMode::IcrPath));
}

TEST_F(FirmwareWithoutIcrPath, AStoredBlockWithIcrPathFallsBackToTheDefaults) {
  // A valid block (as a firmware with the mode stored it): steer_kp 9 and
  // transient_mode icr-path. Refused as a whole, like any refused stored value.
  struct Src {
    static bool next(const void*, uint8_t i, uint8_t* id, float* v) {
      if (i > 1) return false;
      *id = i == 0 ? static_cast<uint8_t>(ParamId::SteerKp) : kTransientModeId;
      *v = i == 0 ? 9.0f : 1.0f;
      return true;
    }
  };
  ASSERT_EQ(store_param_block(storage, Src::next, nullptr), ParamBlockStatus::Ok);
  boot();
  EXPECT_TRUE(firmware->params_defaulted());
  hl::Telemetry t;
  firmware->telemetry(&t);
  EXPECT_TRUE(t.flags & hl::flag::kParamsDefaulted);
  EXPECT_EQ(transient_mode(), 0.0f);
  float kp = 0.0f;
  ASSERT_EQ(firmware->get_param(ParamId::SteerKp, &kp), hl::Error::Ok);
  EXPECT_EQ(kp, 6.0f);  // the default
}

}  // namespace
