#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../support/tolerances.hpp"
#include "htetro/link/send.hpp"
#include "htetro/link/telemetry.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::payload_of;
namespace hl = htetro::link;
using hl::Error;

namespace {
hl::Telemetry sample() {
  hl::Telemetry t{};
  t.time_us = 0x01020304u;
  const int16_t beta[4] = {31416, -31416, 1, -12345};  // [1e-4 rad]
  for (int i = 0; i < 4; ++i) t.beta_e4[i] = beta[i];
  for (int w = 0; w < 8; ++w) {
    t.encoder[w] = (w % 2 ? -1 : 1) * (100000 * w + 17);
    t.wheel_mrad[w] = static_cast<int16_t>(-15000 + 4286 * w);
  }
  t.switches = 0xA5;
  t.magnets = 0x0F;
  t.faults = hl::fault::kWatchdog | hl::fault::kHingeStall;
  t.mode = hl::RunMode::Twist;
  t.shape = htetro::Shape::S;
  t.flags = hl::flag::kHandshake | hl::flag::kLocked;
  t.overruns = 1;
  t.bad_frames = 2;
  t.bad_crc = 3;
  t.rejected = 4;
  t.last_seq = 0xFFFE;
  const int16_t bd[4] = {5000, -2500, 30000, -31000};
  for (int i = 0; i < 4; ++i) t.beta_d_e4[i] = bd[i];
  t.transient = 2;
  t.residual_e4 = 123;
  t.scale_e4 = 7500;
  t.bus_refused = 0xBEEF;
  t.move = 0x0D;      // hinge 1, phase 3
  t.hinge_deg = 122;  // 90 deg
  t.lattice = 13;
  return t;
}
}  // namespace

TEST(Telemetry, RoundTripsExactly) {
  const hl::Telemetry in = sample();
  const Bytes p = payload_of(in);
  ASSERT_EQ(p.size(), hl::kTelemetrySize);
  hl::Telemetry out{};
  ASSERT_TRUE(hl::decode(p.data(), p.size(), &out).ok());
  EXPECT_EQ(out.time_us, in.time_us);
  for (uint8_t i = 0; i < 4; ++i) {
    EXPECT_EQ(out.beta_e4[i], in.beta_e4[i]) << int(i);  // integers: exact
    EXPECT_NEAR(out.beta(i), in.beta_e4[i] * 1e-4, htetro_test::kDoubleRoundoff) << int(i);
  }
  for (uint8_t w = 0; w < 8; ++w) {
    EXPECT_EQ(out.encoder[w], in.encoder[w]);
    EXPECT_EQ(out.wheel_mrad[w], in.wheel_mrad[w]) << w;  // integers: exact
    EXPECT_NEAR(out.wheel_rate(w), in.wheel_mrad[w] * 1e-3, htetro_test::kDoubleRoundoff) << int(w);
  }
  for (uint8_t i = 0; i < 4; ++i)
    EXPECT_NEAR(out.beta_d(i), in.beta_d_e4[i] * 1e-4, htetro_test::kDoubleRoundoff) << int(i);
  EXPECT_EQ(out.transient, 2);
  EXPECT_NEAR(out.residual_rad(), 0.0123, htetro_test::kDoubleRoundoff);
  EXPECT_NEAR(out.propulsion_scale(), 0.75, htetro_test::kDoubleRoundoff);
  EXPECT_EQ(out.move_hinge(), 1);
  EXPECT_EQ(out.move_phase(), 3);
  EXPECT_NEAR(out.hinge_estimate(), M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_EQ(out.lattice, 13);
  EXPECT_EQ(out.bus_refused, 0xBEEF);
  EXPECT_EQ(out.switches, 0xA5);
  EXPECT_EQ(out.magnets, 0x0F);
  EXPECT_EQ(out.faults, in.faults);
  EXPECT_EQ(out.mode, hl::RunMode::Twist);
  EXPECT_EQ(out.shape, htetro::Shape::S);
  EXPECT_EQ(out.flags, in.flags);
  EXPECT_EQ(out.overruns, 1);
  EXPECT_EQ(out.bad_frames, 2);
  EXPECT_EQ(out.bad_crc, 3);
  EXPECT_EQ(out.rejected, 4);
  EXPECT_EQ(out.last_seq, 0xFFFE);
}

TEST(Telemetry, FieldsSitAtTheirDocumentedOffsets) {
  const Bytes p = payload_of(sample());
  EXPECT_EQ(p[0], 0x85);
  EXPECT_EQ((Bytes(p.begin() + 1, p.begin() + 5)), (Bytes{0x04, 0x03, 0x02, 0x01}));
  EXPECT_EQ(p[5] | (p[6] << 8), 31416);                           // steer[0] = 3.1416 rad in 1e-4 rad
  EXPECT_EQ(p[13], 17);                                           // encoder[0] = 17, little-endian
  EXPECT_EQ(static_cast<int16_t>(p[45] | (p[46] << 8)), -15000);  // rate[0] = -15 rad/s in 1e-3
  EXPECT_EQ(p[61], 0xA5);
  EXPECT_EQ(p[62], 0x0F);
  EXPECT_EQ(p[63] | (p[64] << 8), hl::fault::kWatchdog | hl::fault::kHingeStall);
  EXPECT_EQ(p[65], static_cast<uint8_t>(hl::RunMode::Twist));
  EXPECT_EQ(p[66], static_cast<uint8_t>(htetro::Shape::S));
  EXPECT_EQ(p[76] | (p[77] << 8), 0xFFFE);
}

TEST(Telemetry, QuantiseSaturatesAndMapsNonFiniteToNotAvailable) {
  EXPECT_EQ(hl::quantize(100.0f, hl::kSteerPerLsb), 32767);
  EXPECT_EQ(hl::quantize(-100.0f, hl::kSteerPerLsb), -32767);
  EXPECT_EQ(hl::quantize(std::numeric_limits<float>::quiet_NaN(), 1.0f), hl::kNotAvailable);
  EXPECT_EQ(hl::quantize(std::numeric_limits<float>::infinity(), 1.0f), hl::kNotAvailable);
  EXPECT_EQ(hl::quantize(-0.00015f, hl::kSteerPerLsb), -2);  // rounds half away from zero
  EXPECT_TRUE(std::isnan(hl::dequantize(hl::kNotAvailable, hl::kSteerLsb)));
  hl::Telemetry t = sample();
  t.beta_e4[2] = hl::quantize(std::numeric_limits<float>::quiet_NaN(), hl::kSteerPerLsb);
  t.hinge_deg = hl::quantize_hinge(std::numeric_limits<float>::infinity());
  const Bytes p = payload_of(t);
  hl::Telemetry out{};
  ASSERT_TRUE(hl::decode(p.data(), p.size(), &out).ok());
  EXPECT_TRUE(std::isnan(out.beta(2)));
  EXPECT_TRUE(std::isnan(out.hinge_estimate()));
}

TEST(Telemetry, BadModeOrShapeIsBadEnum) {
  Bytes p = payload_of(sample());
  hl::Telemetry out{};
  p[65] = hl::kRunModeCount;
  auto r = hl::decode(p.data(), p.size(), &out);
  EXPECT_EQ(r.error, Error::BadEnum);
  EXPECT_EQ(r.detail, 65);
  p = payload_of(sample());
  p[66] = htetro::kShapeCount;
  r = hl::decode(p.data(), p.size(), &out);
  EXPECT_EQ(r.error, Error::BadEnum);
  EXPECT_EQ(r.detail, 66);
  p.pop_back();
  EXPECT_EQ(hl::decode(p.data(), p.size(), &out).error, Error::BadLength);
}

// The link budget of docs/protocol.md: bytes on the wire per 50 Hz tick.
TEST(Telemetry, WireBudgetPerTickAt50Hz) {
  uint8_t wire[hl::kMaxWireFrame];
  const size_t up = hl::encode_message_frame(sample(), wire, sizeof wire);
  const size_t down = hl::encode_message_frame(hl::TwistCmd{1, 0.1f, 0.0f, 0.2f}, wire, sizeof wire);
  EXPECT_EQ(up, 100u);                         // firmware -> host: telemetry (96-byte payload, protocol 3)
  EXPECT_EQ(down, 19u);                        // host -> firmware: one twist command
  const double bytes_per_s = 115200.0 / 10.0;  // 8N1: 10 bits a byte
  EXPECT_NEAR(50.0 * static_cast<double>(up) / bytes_per_s, 0.434, 0.001);
  EXPECT_NEAR(50.0 * static_cast<double>(down) / bytes_per_s, 0.0825, 0.001);
}

// The names generated beside the fields, in wire order, with their offsets.
TEST(Telemetry, FieldNamesAndOffsetsComeFromTheOneList) {
  ASSERT_EQ(hl::kTelemetryFieldCount, 23);
  EXPECT_STREQ(hl::telemetry_field_name(0), "time_us");
  EXPECT_STREQ(hl::telemetry_field_name(1), "beta_e4");
  EXPECT_STREQ(hl::telemetry_field_name(hl::kTelemetryFieldCount - 1), "lattice");
  EXPECT_EQ(hl::telemetry_field_name(hl::kTelemetryFieldCount), nullptr);
  EXPECT_EQ(hl::telemetry_at::beta_e4, 5);
  EXPECT_EQ(hl::telemetry_at::mode, 65);
  EXPECT_EQ(hl::telemetry_at::beta_d_e4, 78);
  EXPECT_EQ(hl::telemetry_at::lattice, 95);
}

// The ring encoders of send.hpp give encode_message_frame's bytes from any
// head: the telemetry frame (the path of this build), and the streaming
// path the AVR takes for it (type byte + the struct's bytes, no payload copy).
TEST(Telemetry, RingFramesEqualEncodeMessageFrameFromEveryHead) {
  const hl::Telemetry t = sample();
  uint8_t flat[hl::kMaxWireFrame];
  const size_t want = hl::encode_message_frame(t, flat, sizeof flat);
  ASSERT_EQ(want, hl::max_wire_size(hl::kTelemetrySize));
  const Bytes p = payload_of(t);
  for (size_t head = 0; head < 256; ++head) {
    uint8_t ring[256];
    uint8_t typed[256];
    for (size_t i = 0; i < 256; ++i) ring[i] = typed[i] = 0xA5;
    ASSERT_EQ(hl::encode_telemetry_frame_ring(t, ring, static_cast<uint8_t>(head)), want);
    ASSERT_EQ(
        hl::encode_typed_frame_ring(p[0], p.data() + 1, p.size() - 1, typed, static_cast<uint8_t>(head)),
        want);
    for (size_t i = 0; i < want; ++i) {
      ASSERT_EQ(ring[(head + i) & 0xFF], flat[i]) << "head " << head << " byte " << i;
      ASSERT_EQ(typed[(head + i) & 0xFF], flat[i]) << "head " << head << " byte " << i;
    }
    for (size_t i = want; i < 256; ++i) ASSERT_EQ(ring[(head + i) & 0xFF], 0xA5);
  }
}
