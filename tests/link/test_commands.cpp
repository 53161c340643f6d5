#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "htetro/link/commands.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::payload_of;
namespace hl = htetro::link;
using hl::Error;
using htetro::Shape;

namespace {
constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

template <typename M>
M round_trip(const M& in, size_t expected_size) {
  const Bytes p = payload_of(in);
  EXPECT_EQ(p.size(), expected_size);
  M out{};
  const hl::ParseResult r = hl::decode(p.data(), p.size(), &out);
  EXPECT_TRUE(r.ok()) << static_cast<int>(r.error);
  EXPECT_EQ(r.seq, in.seq);
  return out;
}

template <typename M>
hl::ParseResult decode_bytes(const Bytes& p) {
  M out{};
  return hl::decode(p.data(), p.size(), &out);
}
}  // namespace

TEST(Commands, HelloRoundTrips) {
  const auto m = round_trip(hl::HelloCmd{65535, hl::kProtocolVersion}, hl::kHelloSize);
  EXPECT_EQ(m.seq, 65535);
  EXPECT_EQ(m.protocol_version, hl::kProtocolVersion);
}

TEST(Commands, TwistRoundTripsExactly) {
  const auto m = round_trip(hl::TwistCmd{0x1234, 0.25f, -0.5f, 1.0f}, hl::kTwistSize);
  EXPECT_EQ(m.vx, 0.25f);
  EXPECT_EQ(m.vy, -0.5f);
  EXPECT_EQ(m.omega, 1.0f);
}

TEST(Commands, TwistPayloadIsByteExactLittleEndian) {
  EXPECT_EQ(
      payload_of(hl::TwistCmd{0x1234, 0.25f, -0.5f, 1.0f}),
      (Bytes{0x02, 0x34, 0x12, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x80, 0x3F}));
}

TEST(Commands, IcrTwistRoundTrips) {
  const auto m = round_trip(hl::IcrTwistCmd{3, -1.5f, 0.3f, -0.2f}, hl::kIcrTwistSize);
  EXPECT_EQ(m.gamma, -1.5f);
  EXPECT_EQ(m.speed, 0.3f);
  EXPECT_EQ(m.omega, -0.2f);
}

TEST(Commands, BodylessCommandsRoundTrip) {
  EXPECT_EQ(round_trip(hl::StopCmd{9}, hl::kStopSize).seq, 9);
  EXPECT_EQ(round_trip(hl::ReleaseLockCmd{10}, hl::kReleaseLockSize).seq, 10);
  EXPECT_EQ(payload_of(hl::StopCmd{0x0201}), (Bytes{0x04, 0x01, 0x02}));
}

TEST(Commands, ShapeCommandsRoundTripForEveryShape) {
  for (uint8_t s = 0; s < htetro::kShapeCount; ++s) {
    EXPECT_EQ(round_trip(hl::ConfirmShapeCmd{s, static_cast<Shape>(s)}, hl::kConfirmShapeSize).shape,
              static_cast<Shape>(s));
    EXPECT_EQ(round_trip(hl::SetShapeCmd{s, static_cast<Shape>(s)}, hl::kSetShapeSize).shape,
              static_cast<Shape>(s));
  }
}

TEST(Commands, DriveModuleRoundTrips) {
  const auto m = round_trip(hl::DriveModuleCmd{77, 3, -12.5f, 7.25f}, hl::kDriveModuleSize);
  EXPECT_EQ(m.module, 3);
  EXPECT_EQ(m.left, -12.5f);
  EXPECT_EQ(m.right, 7.25f);
}

TEST(Commands, DriveAllRoundTrips) {
  hl::DriveAllCmd in{5, {}};
  for (int w = 0; w < 8; ++w) in.rate[w] = static_cast<float>(w) - 3.5f;
  const auto m = round_trip(in, hl::kDriveAllSize);
  for (int w = 0; w < 8; ++w) EXPECT_EQ(m.rate[w], in.rate[w]);
}

TEST(Commands, ClearFaultsAndParamsRoundTrip) {
  EXPECT_EQ(round_trip(hl::ClearFaultsCmd{1, 0xBEEF}, hl::kClearFaultsSize).mask, 0xBEEF);
  EXPECT_EQ(round_trip(hl::GetParamCmd{2, 14}, hl::kGetParamSize).id, 14);
  const auto s = round_trip(hl::SetParamCmd{3, 8, 4.5f}, hl::kSetParamSize);
  EXPECT_EQ(s.id, 8);
  EXPECT_EQ(s.value, 4.5f);
}

TEST(Commands, EncodeIntoTooSmallBufferReturnsZero) {
  uint8_t buf[hl::kDriveAllSize];
  EXPECT_EQ(hl::encode(hl::TwistCmd{1, 0, 0, 0}, buf, hl::kTwistSize - 1), 0u);
  EXPECT_EQ(hl::encode(hl::DriveAllCmd{1, {}}, buf, hl::kDriveAllSize - 1), 0u);
  EXPECT_EQ(hl::encode(hl::StopCmd{1}, buf, 2), 0u);
}

TEST(Commands, WrongLengthIsBadLengthWithTheExpectedSize) {
  Bytes p = payload_of(hl::TwistCmd{4, 0, 0, 0});
  Bytes longer = p;
  longer.push_back(0);
  p.pop_back();
  for (const Bytes& b : {p, longer}) {
    const auto r = decode_bytes<hl::TwistCmd>(b);
    EXPECT_EQ(r.error, Error::BadLength);
    EXPECT_EQ(r.detail, hl::kTwistSize);
    EXPECT_EQ(r.seq, 4);
  }
}

TEST(Commands, NonFiniteFloatsAreNotFiniteWithTheirOffset) {
  for (float bad : {kNan, kInf, -kInf}) {
    for (int field = 0; field < 3; ++field) {
      float v[3] = {0.1f, 0.1f, 0.1f};
      v[field] = bad;
      const auto r = decode_bytes<hl::TwistCmd>(payload_of(hl::TwistCmd{6, v[0], v[1], v[2]}));
      EXPECT_EQ(r.error, Error::NotFinite);
      EXPECT_EQ(r.detail, 3 + 4 * field);
      EXPECT_EQ(r.seq, 6);
    }
  }
  const auto d = decode_bytes<hl::DriveAllCmd>(payload_of(hl::DriveAllCmd{1, {0, 0, 0, 0, 0, 0, 0, kNan}}));
  EXPECT_EQ(d.error, Error::NotFinite);
  EXPECT_EQ(d.detail, 3 + 4 * 7);
  EXPECT_EQ(decode_bytes<hl::DriveModuleCmd>(payload_of(hl::DriveModuleCmd{1, 0, 0, -kInf})).detail, 8);
  EXPECT_EQ(decode_bytes<hl::SetParamCmd>(payload_of(hl::SetParamCmd{1, 8, kNan})).error, Error::NotFinite);
}

TEST(Commands, ValuesPastTheSanityBoundsAreOutOfRange) {
  auto r = decode_bytes<hl::TwistCmd>(payload_of(hl::TwistCmd{1, hl::kMaxLinearSpeed * 1.01f, 0, 0}));
  EXPECT_EQ(r.error, Error::OutOfRange);
  EXPECT_EQ(r.detail, 3);
  r = decode_bytes<hl::TwistCmd>(payload_of(hl::TwistCmd{1, 0, 0, -hl::kMaxYawRate * 1.01f}));
  EXPECT_EQ(r.error, Error::OutOfRange);
  EXPECT_EQ(r.detail, 11);
  EXPECT_TRUE(decode_bytes<hl::TwistCmd>(payload_of(hl::TwistCmd{1, hl::kMaxLinearSpeed, 0, 0})).ok());
  r = decode_bytes<hl::IcrTwistCmd>(payload_of(hl::IcrTwistCmd{1, 1.6f, 0, 0}));
  EXPECT_EQ(r.error, Error::OutOfRange);
  EXPECT_EQ(r.detail, 3);
  r = decode_bytes<hl::DriveModuleCmd>(payload_of(hl::DriveModuleCmd{1, 0, 31.0f, 0}));
  EXPECT_EQ(r.error, Error::OutOfRange);
  EXPECT_EQ(r.detail, 4);
}

TEST(Commands, OutOfRangeEnumsAreBadEnum) {
  Bytes p = payload_of(hl::SetShapeCmd{1, Shape::J});
  p[3] = htetro::kShapeCount;
  EXPECT_EQ(decode_bytes<hl::SetShapeCmd>(p).error, Error::BadEnum);
  EXPECT_EQ(decode_bytes<hl::SetShapeCmd>(p).detail, 3);
  p[0] = static_cast<uint8_t>(hl::MsgType::ConfirmShape);
  EXPECT_EQ(decode_bytes<hl::ConfirmShapeCmd>(p).error, Error::BadEnum);
  Bytes d = payload_of(hl::DriveModuleCmd{1, 0, 1, 1});
  d[3] = hl::kModules;
  EXPECT_EQ(decode_bytes<hl::DriveModuleCmd>(d).error, Error::BadEnum);
}

TEST(Commands, ParameterChecksCarryTheParameterId) {
  auto r = decode_bytes<hl::GetParamCmd>(payload_of(hl::GetParamCmd{1, hl::kParamIdLimit}));
  EXPECT_EQ(r.error, Error::UnknownParam);
  EXPECT_EQ(r.detail, hl::kParamIdLimit);
  r = decode_bytes<hl::SetParamCmd>(payload_of(hl::SetParamCmd{1, 200, 1.0f}));
  EXPECT_EQ(r.error, Error::UnknownParam);
  r = decode_bytes<hl::SetParamCmd>(payload_of(hl::SetParamCmd{1, 0, 0.25f}));  // block_side
  EXPECT_EQ(r.error, Error::ReadOnly);
  EXPECT_EQ(r.detail, 0);
  r = decode_bytes<hl::SetParamCmd>(payload_of(hl::SetParamCmd{1, 8, 51.0f}));  // steer_kp max 50
  EXPECT_EQ(r.error, Error::OutOfRange);
  EXPECT_EQ(r.detail, 8);
  r = decode_bytes<hl::SetParamCmd>(payload_of(hl::SetParamCmd{1, 8, -0.1f}));
  EXPECT_EQ(r.error, Error::OutOfRange);
}

TEST(Commands, FailedDecodeLeavesTheOutputUntouched) {
  hl::TwistCmd out{111, 1.0f, 2.0f, 3.0f};
  const Bytes p = payload_of(hl::TwistCmd{5, 0.1f, kNan, 0.1f});
  EXPECT_FALSE(hl::decode(p.data(), p.size(), &out).ok());
  EXPECT_EQ(out.seq, 111);
  EXPECT_EQ(out.vx, 1.0f);
}
