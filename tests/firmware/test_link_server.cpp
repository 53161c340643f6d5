// LinkServer against the firmware on the native fakes: handshake, sequence
// rules, dispatch, NACK codes, corrupted frames, telemetry per tick, and the
// one parameter table.
#include <cmath>
#include <cstring>
#include <vector>

#include "app/link_server.hpp"
#include "firmware_fixture.hpp"
#include "htetro/link/link.hpp"
#include "htetro/transform_plan.hpp"
#include "htetro_host/robot_interface.hpp"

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

  /// Everything the server sent since the last call, decoded; the payload
  /// of the last Telemetry frame is kept in last_telemetry_payload.
  std::vector<hl::Reply> replies() {
    std::vector<hl::Reply> out;
    for (uint8_t b : host.tx) {
      if (decoder.feed(b) == hl::FrameStatus::Frame) {
        hl::Reply r;
        EXPECT_TRUE(hl::parse_reply(decoder.payload(), decoder.payload_size(), &r).ok());
        out.push_back(r);
        if (r.type == hl::MsgType::Telemetry)
          last_telemetry_payload.assign(decoder.payload(), decoder.payload() + decoder.payload_size());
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
  std::vector<uint8_t> last_telemetry_payload;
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

// A full transmit ring drops whole frames, counted, never a part of one:
// the host still reads only intact frames once the stream takes bytes again.
TEST_F(LinkServerTest, FullTransmitRingDropsWholeFramesOnly) {
  fw.begin();
  ASSERT_TRUE(fw.set_telemetry_hz(50));
  host.tx_capacity = 0;  // the stream takes nothing: the ring fills
  for (int i = 0; i < 6; ++i) link_tick();
  const size_t frame = hl::max_wire_size(hl::kTelemetrySize);
  const size_t fit = LinkServer::kTxCapacity / frame;  // 2 telemetry frames of 100 B
  EXPECT_EQ(server.tx_pending(), fit * frame);
  EXPECT_GE(server.tx_dropped(), 1u);
  host.tx_capacity = 64;
  server.poll();
  server.poll();
  server.poll();
  server.poll();
  EXPECT_EQ(server.tx_pending(), 0u);
  EXPECT_EQ(of_type(hl::MsgType::Telemetry).size(), fit);
  EXPECT_EQ(decoder.counters().bad_crc, 0u);
  EXPECT_EQ(decoder.counters().bad_frame, 0u);
}

/// A stream that drains the server's ring itself, as the AVR host UART's
/// interrupt does: take(k) sends up to k bytes from the ring's tail.
class RingDrainingStream : public fake::ByteStream {
 public:
  bool attach_tx_ring(hal::TxRing* r) override {
    ring = r;
    return true;
  }
  void tx_ring_written() override { ++kicks; }
  uint8_t write(const uint8_t* data, uint8_t n) override {
    ++writes;
    return fake::ByteStream::write(data, n);
  }
  void take(size_t k) {
    while (k-- > 0 && ring->tail != ring->head) {
      tx.push_back(ring->buf[ring->tail]);
      ring->tail = static_cast<uint8_t>(ring->tail + 1);
    }
  }
  hal::TxRing* ring = nullptr;
  int kicks = 0;
  int writes = 0;
};

// The zero-copy path: frames encoded into the ring are taken by the stream
// (random chunks, the ring wrapping ~100 times) and decode intact, one
// telemetry frame a tick; write() is never used, every frame kicks the stream.
TEST_F(LinkServerTest, AStreamThatDrainsTheRingGetsEveryFrameIntact) {
  RingDrainingStream ring_host;
  LinkServer ring_server(fw, ring_host);
  ASSERT_NE(ring_host.ring, nullptr);
  fw.begin();
  ASSERT_TRUE(fw.set_telemetry_hz(50));
  uint32_t seed = 7u;
  const int ticks_run = 260;
  for (int t = 0; t < ticks_run; ++t) {
    for (int i = 0; i < 20; ++i) {
      clock.advance_us(1000);
      fw.poll();
      ring_server.poll_when_needed(!ring_host.rx.empty(), fw.tick_count());
      seed = seed * 1664525u + 1013904223u;
      ring_host.take(seed >> 28);  // 0..15 bytes a ms (the UART sends ~11.5)
    }
    ticks.pending = 1;
    fw.poll();
    ring_server.poll_when_needed(!ring_host.rx.empty(), fw.tick_count());
  }
  ring_host.take(1000);
  size_t telemetry = 0;
  for (uint8_t b : ring_host.tx) {
    if (decoder.feed(b) == hl::FrameStatus::Frame) {
      hl::Reply r;
      ASSERT_TRUE(hl::parse_reply(decoder.payload(), decoder.payload_size(), &r).ok());
      if (r.type == hl::MsgType::Telemetry) ++telemetry;
    }
  }
  EXPECT_EQ(decoder.counters().bad_crc, 0u);
  EXPECT_EQ(decoder.counters().bad_frame, 0u);
  EXPECT_EQ(ring_server.tx_dropped(), 0u);
  EXPECT_EQ(telemetry, static_cast<size_t>(ticks_run) + 1);  // + the first poll's frame
  EXPECT_EQ(ring_host.writes, 0);
  EXPECT_EQ(ring_host.kicks, static_cast<int>(telemetry));
  EXPECT_GT(ring_host.tx.size(), 100u * 256u);  // the indices wrapped ~100 times
}

// poll_when_needed is poll() on every pass, minus the passes with nothing to
// do: the same bytes reach the host as with poll() on every pass.
TEST_F(LinkServerTest, PollWhenNeededSendsWhatPollSends) {
  fw.begin();
  lock(Shape::O);
  handshake();
  replies();
  std::vector<uint8_t> every_pass, when_needed;
  for (int variant = 0; variant < 2; ++variant) {
    fake::ByteStream stream;
    LinkServer s(fw, stream);
    for (int t = 0; t < 12; ++t) {
      if (t == 3) {
        uint8_t wire[hl::kMaxWireFrame];
        const size_t n = hl::encode_message_frame(hl::HelloCmd{100, hl::kProtocolVersion}, wire, sizeof wire);
        stream.push_rx(std::vector<uint8_t>(wire, wire + n));
      }
      for (int i = 0; i < 20; ++i) {
        if (variant == 0)
          s.poll();
        else
          s.poll_when_needed(!stream.rx.empty(), fw.tick_count());
      }
      ticks.pending = 1;
      fw.poll();
    }
    (variant == 0 ? every_pass : when_needed) = stream.tx;
  }
  EXPECT_GT(every_pass.size(), 0u);
  EXPECT_EQ(when_needed, every_pass);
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

// --- Firmware-filled telemetry -> wire -> host, every field ---

/// Shape T locked and driven through the link, the steering encoders at
/// distinct angles, the wheel counters at distinct counts, and the link's
/// counters raised (a garbage frame, a bad CRC, a stale command); then one
/// more tick's frame is taken apart.
class TelemetryRoundTripTest : public LinkServerTest {
 protected:
  void SetUp() override {
    fw.begin();
    ASSERT_TRUE(fw.set_telemetry_hz(50));
    handshake();
    switches.closed = fw.config().lock.shape[static_cast<uint8_t>(Shape::T)].switches;
    send(hl::ConfirmShapeCmd{101, Shape::T});
    for (int i = 0; i < 3; ++i) link_tick();
    ASSERT_TRUE(fw.lock().locked_in(Shape::T));
    const uint16_t counts[4] = {100, 3900, 2048, 1500};
    for (uint8_t m = 0; m < 4; ++m) {
      encoder.counts[m] = counts[m];
      unit(m).enc_m1 = 1000 * (m + 1) + 11;
      unit(m).enc_m2 = -(1000 * (m + 1) + 22);  // mirrored: forward on the wire
    }
    for (uint16_t seq = 102; seq < 110; ++seq) {
      send(hl::TwistCmd{seq, 0.15f, 0.05f, 0.3f});
      link_tick();
    }
    send_raw({0x01, 0x00});  // too short: a bad frame
    {                        // a Stop whose CRC is wrong
      uint8_t wire[hl::kMaxWireFrame];
      std::vector<uint8_t> f(wire, wire + hl::encode_message_frame(hl::StopCmd{111}, wire, sizeof wire));
      ASSERT_GE(f.size(), 4u);
      uint8_t& crc_byte = f[f.size() - 3];
      crc_byte = static_cast<uint8_t>(crc_byte == 0x01 ? 0x02 : 0x01);  // never 0: COBS stays valid
      send_raw(f);
    }
    send(hl::TwistCmd{105, 0.15f, 0.05f, 0.3f});  // stale: rejected
    for (int i = 0; i < 3; ++i) link_tick();
    replies();
    send(hl::TwistCmd{110, 0.15f, 0.05f, 0.3f});
    link_tick();
    const std::vector<hl::Reply> t = of_type(hl::MsgType::Telemetry);
    ASSERT_FALSE(t.empty());
    received = t.back().telemetry;
    ASSERT_EQ(last_telemetry_payload.size(), hl::kTelemetrySize);
    // What the firmware fills, into a poisoned frame (a field it forgot
    // keeps 0xA5 bytes), then the link's own part.
    std::memset(&filled, 0xA5, sizeof filled);
    fw.telemetry(&filled);
    filled.flags = static_cast<uint8_t>(filled.flags | hl::flag::kHandshake);
    filled.bad_frames = static_cast<uint16_t>(server.counters().bad_frame + server.counters().overlong);
    filled.bad_crc = server.counters().bad_crc;
    filled.rejected = server.rejected();
    filled.last_seq = server.last_seq();
    host_view = htetro::host::module_telemetry_from(received, 1.5, 0.05);
  }

  /// The field's value went out at its offset, little-endian, and came back.
  template <typename T>
  void check(const T& sent, const T& got, const T& host_got, uint8_t at, const char* name) {
    uint64_t v = 0;
    std::memcpy(&v, &sent, sizeof sent);  // little-endian host
    for (size_t k = 0; k < sizeof(T); ++k) {
      EXPECT_EQ(last_telemetry_payload[at + k], static_cast<uint8_t>(v >> (8 * k))) << name << " byte " << k;
    }
    EXPECT_EQ(std::memcmp(&got, &sent, sizeof sent), 0) << name << ": the host decoded another value";
    EXPECT_EQ(std::memcmp(&host_got, &sent, sizeof sent), 0)
        << name << ": the host's view holds another value";
  }
  template <typename T, size_t N>
  void check(const T (&sent)[N], const T (&got)[N], const T (&host_got)[N], uint8_t at, const char* name) {
    for (size_t i = 0; i < N; ++i)
      check(sent[i], got[i], host_got[i], static_cast<uint8_t>(at + i * sizeof(T)), name);
  }

  hl::Telemetry received{};
  hl::Telemetry filled{};
  htetro::host::ModuleTelemetry host_view;
};

// One test a field of HTETRO_TELEMETRY_FIELDS.
#define HTETRO_ROUND_TRIP_TEST(T, name, ...)                                                \
  TEST_F(TelemetryRoundTripTest, name) {                                                    \
    check(filled.name, received.name, host_view.frame.name, hl::telemetry_at::name, #name); \
  }
HTETRO_TELEMETRY_FIELDS(HTETRO_ROUND_TRIP_TEST, HTETRO_ROUND_TRIP_TEST)
#undef HTETRO_ROUND_TRIP_TEST

// The values themselves, against their sources: the fakes, the firmware's
// state and the core.
TEST_F(TelemetryRoundTripTest, CarriesTheFirmwaresValuesInSiUnits) {
  for (uint8_t m = 0; m < 4; ++m) {
    const double beta = sm::wrap_pi(encoder.counts[m] * 2.0 * M_PI / 4096.0);  // identity calibration
    EXPECT_NEAR(host_view.beta(m), beta, 0.5e-4 + 1e-9) << int(m);
    EXPECT_EQ(received.encoder[2 * m], 1000 * (m + 1) + 11) << int(m);
    EXPECT_EQ(received.encoder[2 * m + 1], 1000 * (m + 1) + 22) << int(m);
    EXPECT_NEAR(host_view.wheel_left(m), fw.output().left[m], 1e-6) << int(m);
    EXPECT_NEAR(host_view.wheel_right(m), fw.output().right[m], 1e-6) << int(m);
    EXPECT_NE(received.wheel_mrad[2 * m], 0) << int(m);
    EXPECT_NEAR(host_view.speed[m],
                0.05 * 0.5 * static_cast<double>(fw.output().left[m] + fw.output().right[m]), 1e-6);
    EXPECT_TRUE(std::isfinite(host_view.beta_d(m))) << int(m);
  }
  EXPECT_EQ(received.switches, fw.config().lock.shape[static_cast<uint8_t>(Shape::T)].switches);
  EXPECT_EQ(received.magnets, fw.lock().magnets());
  EXPECT_NE(received.magnets, 0);
  EXPECT_EQ(received.faults, 0);
  EXPECT_EQ(received.mode, hl::RunMode::Twist);
  EXPECT_EQ(received.shape, Shape::T);
  EXPECT_EQ(received.flags, hl::flag::kHandshake | hl::flag::kLocked | hl::flag::kMotorPower);
  EXPECT_EQ(received.bad_frames, 1);
  EXPECT_EQ(received.bad_crc, 1);
  EXPECT_EQ(received.rejected, 1);
  EXPECT_EQ(received.last_seq, 110);
  EXPECT_GT(host_view.propulsion_scale(), 0.0);
  EXPECT_LE(host_view.propulsion_scale(), 1.0);
  EXPECT_EQ(received.lattice, htetro::lattice_state_index(fw.lock().lattice()));
  EXPECT_EQ(received.move, 0);  // no hinge move ran
  EXPECT_TRUE(std::isnan(host_view.hinge_estimate()));
  EXPECT_FALSE(host_view.transforming());
  EXPECT_NEAR(host_view.stamp, 1.5, 0.0);
}

}  // namespace
}  // namespace fwtest
