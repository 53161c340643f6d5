// LinkServer against the firmware on the native fakes: handshake, sequence
// rules, dispatch, NACK codes, corrupted frames, telemetry per tick, and the
// one parameter table.
#include <vector>

#include "app/link_server.hpp"
#include "firmware_fixture.hpp"
#include "htetro/link/link.hpp"

namespace fwtest {
namespace {

namespace hl = htetro::link;

class LinkServerTest : public FirmwareTest {
 protected:
  LinkServerTest() : server(fw, host) {}

  template <typename M>
  void send(const M& m) {
    uint8_t wire[hl::kMaxWireFrame];
    const size_t n = hl::encode_message_frame(m, wire, sizeof wire);
    host.push_rx(std::vector<uint8_t>(wire, wire + n));
  }
  void send_raw(const std::vector<uint8_t>& b) { host.push_rx(b); }

  /// One tick with the server polled on every firmware poll.
  void link_tick() {
    for (int i = 0; i < 20; ++i) {
      clock.advance_us(1000);
      fw.poll();
      server.poll();
    }
    ticks.pending = 1;
    fw.poll();
    server.poll();
  }

  /// Everything the server sent since the last call, decoded.
  std::vector<hl::Reply> replies() {
    std::vector<hl::Reply> out;
    for (uint8_t b : host.tx) {
      if (decoder.feed(b) == hl::FrameStatus::Frame) {
        hl::Reply r;
        EXPECT_TRUE(hl::parse_reply(decoder.payload(), decoder.payload_size(), &r).ok());
        out.push_back(r);
      }
    }
    host.tx.clear();
    return out;
  }
  std::vector<hl::Reply> of_type(hl::MsgType t) {
    std::vector<hl::Reply> out;
    for (const hl::Reply& r : replies()) {
      if (r.type == t) out.push_back(r);
    }
    return out;
  }
  hl::Telemetry last_telemetry() {
    const std::vector<hl::Reply> t = of_type(hl::MsgType::Telemetry);
    EXPECT_FALSE(t.empty());
    return t.empty() ? hl::Telemetry{} : t.back().telemetry;
  }

  void handshake() {
    send(hl::HelloCmd{100, hl::kProtocolVersion});
    link_tick();
    const std::vector<hl::Reply> h = of_type(hl::MsgType::HelloReply);
    ASSERT_EQ(h.size(), 1u);
    ASSERT_EQ(h[0].hello_reply.status, hl::Error::Ok);
  }

  LinkServer server;
  hl::FrameDecoder decoder;
};

TEST_F(LinkServerTest, CommandsBeforeHelloAreNackedNoHandshake) {
  fw.begin();
  lock(Shape::I);
  send(hl::TwistCmd{1, 0.2f, 0.0f, 0.0f});
  link_tick();
  const std::vector<hl::Reply> r = of_type(hl::MsgType::Nack);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].nack.error, hl::Error::NoHandshake);
  EXPECT_TRUE(all_units_stopped());
}

TEST_F(LinkServerTest, WrongProtocolVersionIsRefusedAndLeavesTheLinkClosed) {
  fw.begin();
  lock(Shape::I);
  send(hl::HelloCmd{7, static_cast<uint16_t>(hl::kProtocolVersion + 1)});
  link_tick();
  const std::vector<hl::Reply> h = of_type(hl::MsgType::HelloReply);
  ASSERT_EQ(h.size(), 1u);
  EXPECT_EQ(h[0].hello_reply.status, hl::Error::VersionMismatch);
  EXPECT_EQ(h[0].hello_reply.protocol_version, hl::kProtocolVersion);
  send(hl::TwistCmd{8, 0.2f, 0.0f, 0.0f});
  link_tick();
  const std::vector<hl::Reply> r = of_type(hl::MsgType::Nack);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].nack.error, hl::Error::NoHandshake);
  EXPECT_FALSE(server.handshake());
}

TEST_F(LinkServerTest, TwistIsAckedAndMovesTheWheelsReplayIsRejected) {
  fw.begin();
  lock(Shape::I);
  ASSERT_TRUE(fw.set_telemetry_hz(50));  // a frame every tick: the reply's effect shows on the next
  handshake();
  send(hl::TwistCmd{101, 0.2f, 0.0f, 0.0f});
  for (int i = 0; i < 5; ++i) link_tick();
  std::vector<hl::Reply> acks = of_type(hl::MsgType::Ack);
  ASSERT_EQ(acks.size(), 1u);
  EXPECT_EQ(acks[0].ack.seq, 101);
  EXPECT_FALSE(all_units_stopped());
  // The same frame again (a replay) and an older seq: NACKed, not executed.
  send(hl::TwistCmd{101, 0.0f, 0.0f, 0.0f});
  send(hl::TwistCmd{90, 0.0f, 0.0f, 0.0f});
  link_tick();
  std::vector<hl::Reply> r = replies();
  std::vector<hl::Error> errs;
  hl::Telemetry t{};
  for (const hl::Reply& x : r) {
    if (x.type == hl::MsgType::Nack) errs.push_back(x.nack.error);
    if (x.type == hl::MsgType::Telemetry) t = x.telemetry;
  }
  ASSERT_EQ(errs.size(), 2u);
  EXPECT_EQ(errs[0], hl::Error::Duplicate);
  EXPECT_EQ(errs[1], hl::Error::Stale);
  EXPECT_EQ(t.rejected, 2);
  EXPECT_EQ(t.last_seq, 101);
  EXPECT_EQ(t.mode, hl::RunMode::Twist);
  EXPECT_FALSE(all_units_stopped());
}

TEST_F(LinkServerTest, CorruptedFramesAreCountedNeverAnsweredNeverExecuted) {
  fw.begin();
  lock(Shape::I);
  handshake();
  uint8_t wire[hl::kMaxWireFrame];
  const size_t n = hl::encode_message_frame(hl::TwistCmd{101, 0.3f, 0.0f, 0.0f}, wire, sizeof wire);
  for (size_t bit = 0; bit < 8 * (n - 1); bit += 13) {  // bit flips (not in the delimiter)
    std::vector<uint8_t> b(wire, wire + n);
    b[bit / 8] = static_cast<uint8_t>(b[bit / 8] ^ (1u << (bit % 8)));
    send_raw(b);
  }
  send_raw(std::vector<uint8_t>(wire, wire + n / 2));  // truncated, then a delimiter
  send_raw({0x00});
  std::vector<uint8_t> garbage(300, 0x5A);  // overlong garbage
  garbage.push_back(0x00);
  send_raw(garbage);
  for (int i = 0; i < 3; ++i) link_tick();
  const std::vector<hl::Reply> r = replies();
  hl::Telemetry t{};
  for (const hl::Reply& x : r) {
    EXPECT_NE(x.type, hl::MsgType::Ack);
    if (x.type == hl::MsgType::Telemetry) t = x.telemetry;
  }
  EXPECT_TRUE(all_units_stopped());
  EXPECT_GT(t.bad_crc + t.bad_frames, 10);
  EXPECT_GE(t.bad_frames, 2);
  EXPECT_EQ(t.mode, hl::RunMode::Idle);
  // The link still works.
  send(hl::TwistCmd{102, 0.2f, 0.0f, 0.0f});
  for (int i = 0; i < 3; ++i) link_tick();
  EXPECT_EQ(of_type(hl::MsgType::Ack).size(), 1u);
  EXPECT_FALSE(all_units_stopped());
}

TEST_F(LinkServerTest, OneTelemetryFramePerTickWithStateMapped) {
  fw.begin();
  ASSERT_TRUE(fw.set_telemetry_hz(50));
  handshake();
  for (int i = 0; i < 10; ++i) link_tick();
  const std::vector<hl::Reply> t = of_type(hl::MsgType::Telemetry);
  EXPECT_EQ(t.size(), 10u);
  EXPECT_EQ(t.back().telemetry.mode, hl::RunMode::Unlocked);  // not locked yet
  EXPECT_TRUE(t.back().telemetry.flags & hl::flag::kHandshake);
  EXPECT_EQ(t.back().telemetry.time_us - t[t.size() - 2].telemetry.time_us, 20000u);
}

TEST_F(LinkServerTest, LockThroughTheLinkThenDriveThenWatchdogStops) {
  fw.begin();
  handshake();
  switches.closed = fw.config().lock.shape[static_cast<uint8_t>(Shape::T)].switches;
  send(hl::ConfirmShapeCmd{101, Shape::T});
  for (int i = 0; i < 3; ++i) link_tick();
  EXPECT_EQ(of_type(hl::MsgType::Ack).size(), 1u);
  EXPECT_TRUE(fw.lock().locked_in(Shape::T));
  send(hl::TwistCmd{102, 0.2f, 0.0f, 0.0f});
  for (int i = 0; i < 3; ++i) link_tick();
  EXPECT_FALSE(all_units_stopped());
  // Link silent: within the 250 ms watchdog plus the ramp the wheels stop.
  for (int i = 0; i < 40; ++i) link_tick();
  EXPECT_TRUE(all_units_stopped());
  const hl::Telemetry t = last_telemetry();
  EXPECT_TRUE(t.faults & hl::fault::kWatchdog);
  EXPECT_EQ(t.mode, hl::RunMode::Faulted);
  send(hl::TwistCmd{103, 0.2f, 0.0f, 0.0f});
  link_tick();
  std::vector<hl::Reply> n = of_type(hl::MsgType::Nack);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_EQ(n[0].nack.error, hl::Error::FaultLatched);
  send(hl::ClearFaultsCmd{104, hl::fault::kAll});
  send(hl::TwistCmd{105, 0.2f, 0.0f, 0.0f});
  for (int i = 0; i < 3; ++i) link_tick();
  EXPECT_EQ(of_type(hl::MsgType::Ack).size(), 2u);
}

TEST_F(LinkServerTest, ParametersGoThroughTheOneTable) {
  fw.begin();
  handshake();
  send(hl::SetParamCmd{101, static_cast<uint8_t>(hl::ParamId::WheelRateMax), 10.0f});
  send(hl::GetParamCmd{102, static_cast<uint8_t>(hl::ParamId::WatchdogTimeout)});
  link_tick();
  std::vector<hl::Reply> v = of_type(hl::MsgType::ParamValue);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].param_value.value, 10.0f);
  EXPECT_FLOAT_EQ(v[1].param_value.value, 0.25f);
  // Out of range is refused by the parser with the table's check.
  uint8_t payload[hl::kSetParamSize];
  hl::encode(hl::SetParamCmd{103, static_cast<uint8_t>(hl::ParamId::WheelRateMax), 1.0f}, payload,
             sizeof payload);
  payload[4] = 0;
  payload[5] = 0;
  payload[6] = 0xC8;
  payload[7] = 0x42;  // 100.0f
  uint8_t wire[hl::kMaxWireFrame];
  const size_t n = hl::encode_frame(payload, sizeof payload, wire, sizeof wire);
  send_raw(std::vector<uint8_t>(wire, wire + n));
  link_tick();
  std::vector<hl::Reply> nk = of_type(hl::MsgType::Nack);
  ASSERT_EQ(nk.size(), 1u);
  EXPECT_EQ(nk[0].nack.error, hl::Error::OutOfRange);
  float w = 0.0f;
  ASSERT_EQ(fw.get_param(ParamId::WheelRateMax, &w), hl::Error::Ok);
  EXPECT_EQ(w, 10.0f);
}

// The firmware's defaults are the table's defaults (one source of truth).
TEST_F(LinkServerTest, FirmwareDefaultsEqualTheParameterTable) {
  fw.begin();
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    hl::ParamInfo info;
    float v = -1.0f;
    if (!hl::param_info(id, &info)) {
      EXPECT_EQ(fw.get_param(static_cast<ParamId>(id), &v), hl::Error::OutOfRange) << int(id);
      continue;
    }
    ASSERT_EQ(fw.get_param(static_cast<ParamId>(id), &v), hl::Error::Ok) << hl::param_name(id);
    if (id >= static_cast<uint8_t>(hl::ParamId::LockMagnets)) continue;  // the computed lock table
    EXPECT_FLOAT_EQ(v, info.def) << hl::param_name(id);
  }
}

TEST_F(LinkServerTest, TelemetryRateIsOneFrameEveryOneTwoOrFiveTicks) {
  fw.begin();
  EXPECT_EQ(fw.config().link.telemetry_hz, 25);  // default (docs/protocol.md link budget)
  EXPECT_FALSE(fw.set_telemetry_hz(33));
  EXPECT_EQ(fw.config().link.telemetry_hz, 25);
  for (uint8_t hz : {uint8_t{50}, uint8_t{25}, uint8_t{10}}) {
    ASSERT_TRUE(fw.set_telemetry_hz(hz));
    link_tick();
    replies();  // the phase of the previous rate
    for (int i = 0; i < 20; ++i) link_tick();
    EXPECT_EQ(of_type(hl::MsgType::Telemetry).size(), 20u * hz / 50u) << int(hz) << " Hz";
  }
}

// Bounded poll: two frames waiting and a telemetry frame due take three
// calls, one frame's work each (before, one call did all three: up to
// ~120,000 cycles on the ATmega2560).
TEST_F(LinkServerTest, PollHandlesOneFrameACallAndDefersTelemetry) {
  fw.begin();
  lock(Shape::O);
  handshake();
  replies();
  ticks.pending = 1;
  fw.poll();  // a tick: telemetry due
  send(hl::StopCmd{101});
  send(hl::StopCmd{102});
  const uint16_t before = server.accepted();
  server.poll();
  EXPECT_EQ(server.accepted(), before + 1);
  EXPECT_TRUE(of_type(hl::MsgType::Telemetry).empty());
  server.poll();
  EXPECT_EQ(server.accepted(), before + 2);
  EXPECT_TRUE(of_type(hl::MsgType::Telemetry).empty());
  server.poll();
  EXPECT_EQ(of_type(hl::MsgType::Telemetry).size(), 1u);
}

TEST_F(LinkServerTest, TelemetryRateIsTheParameterTelemetryHz) {
  fw.begin();
  float v = 0.0f;
  ASSERT_EQ(fw.get_param(ParamId::TelemetryHz, &v), link::Error::Ok);
  EXPECT_EQ(v, 25.0f);
  EXPECT_EQ(fw.set_param(ParamId::TelemetryHz, 33.0f), link::Error::OutOfRange);  // in range, not a divisor
  EXPECT_EQ(fw.set_param(ParamId::TelemetryHz, 60.0f), link::Error::OutOfRange);
  ASSERT_EQ(fw.set_param(ParamId::TelemetryHz, 10.0f), link::Error::Ok);
  EXPECT_EQ(fw.telemetry_every_ticks(), 5);
  link_tick();
  replies();
  for (int i = 0; i < 20; ++i) link_tick();
  EXPECT_EQ(of_type(hl::MsgType::Telemetry).size(), 4u);
}

}  // namespace
}  // namespace fwtest
