#include <gtest/gtest.h>

#include "htetro/link/parse.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::payload_of;
namespace hl = htetro::link;
using hl::Error;
using hl::MsgType;

namespace {
// One valid payload of every command type.
std::vector<Bytes> all_commands() {
  return {payload_of(hl::HelloCmd{1, hl::kProtocolVersion}),
          payload_of(hl::TwistCmd{2, 0.1f, 0.2f, 0.3f}),
          payload_of(hl::IcrTwistCmd{3, 0.5f, 0.2f, 0.1f}),
          payload_of(hl::StopCmd{4}),
          payload_of(hl::ReleaseLockCmd{5}),
          payload_of(hl::ConfirmShapeCmd{6, htetro::Shape::O}),
          payload_of(hl::SetShapeCmd{7, htetro::Shape::T}),
          payload_of(hl::DriveModuleCmd{8, 2, 1.0f, -1.0f}),
          payload_of(hl::DriveAllCmd{9, {1, 2, 3, 4, 5, 6, 7, 8}}),
          payload_of(hl::ClearFaultsCmd{10, hl::fault::kAll}),
          payload_of(hl::GetParamCmd{11, 5}),
          payload_of(hl::SetParamCmd{12, 5, 100.0f})};
}
std::vector<Bytes> all_replies() {
  hl::Telemetry t{};
  t.mode = hl::RunMode::Idle;
  return {payload_of(hl::HelloReply{1, 1, 0, 1, 0, 0xABCD, Error::Ok}), payload_of(hl::Ack{2, 0x04}),
          payload_of(hl::Nack{3, 0x02, Error::WrongState, 4}), payload_of(hl::ParamValue{4, 5, 250.0f}),
          payload_of(t)};
}
}  // namespace

TEST(ParseCommand, DispatchesEveryCommandType) {
  for (const Bytes& p : all_commands()) {
    hl::Command c;
    const auto r = hl::parse_command(p.data(), p.size(), &c);
    ASSERT_TRUE(r.ok()) << "type " << int(p[0]) << " error " << int(r.error);
    EXPECT_EQ(static_cast<uint8_t>(c.type), p[0]);
    EXPECT_EQ(r.type, p[0]);
  }
  const Bytes p = payload_of(hl::DriveModuleCmd{8, 2, 1.0f, -1.0f});
  hl::Command c;
  ASSERT_TRUE(hl::parse_command(p.data(), p.size(), &c).ok());
  EXPECT_EQ(c.drive_module.module, 2);
  EXPECT_EQ(c.drive_module.right, -1.0f);
}

TEST(ParseCommand, EveryOtherTypeByteIsUnknownTypeWithItsSeq) {
  for (int t = 0; t < 256; ++t) {
    if (hl::is_command_type(static_cast<uint8_t>(t))) continue;
    const Bytes p{static_cast<uint8_t>(t), 0x34, 0x12, 0x00};
    hl::Command c;
    const auto r = hl::parse_command(p.data(), p.size(), &c);
    EXPECT_EQ(r.error, Error::UnknownType) << t;
    EXPECT_EQ(r.type, t);
    EXPECT_EQ(r.seq, 0x1234);
  }
}

TEST(ParseCommand, RepliesAreNotCommands) {
  for (const Bytes& p : all_replies()) {
    hl::Command c;
    EXPECT_EQ(hl::parse_command(p.data(), p.size(), &c).error, Error::UnknownType);
  }
}

TEST(ParseCommand, EveryTruncationOrExtensionIsBadLength) {
  for (const Bytes& full : all_commands()) {
    for (size_t n = 1; n < full.size(); ++n) {
      hl::Command c;
      const auto r = hl::parse_command(full.data(), n, &c);
      EXPECT_EQ(r.error, Error::BadLength) << int(full[0]) << " n " << n;
      EXPECT_EQ(r.detail, full.size());
      EXPECT_EQ(r.seq, n >= 3 ? full[1] | (full[2] << 8) : 0);
    }
    Bytes longer = full;
    longer.push_back(0);
    hl::Command c;
    EXPECT_EQ(hl::parse_command(longer.data(), longer.size(), &c).error, Error::BadLength);
  }
  hl::Command c;
  EXPECT_EQ(hl::parse_command(nullptr, 0, &c).error, Error::BadLength);
}

TEST(ParseReply, DispatchesEveryReplyAndRejectsCommands) {
  for (const Bytes& p : all_replies()) {
    hl::Reply m;
    const auto r = hl::parse_reply(p.data(), p.size(), &m);
    ASSERT_TRUE(r.ok()) << "type " << int(p[0]) << " error " << int(r.error);
    EXPECT_EQ(static_cast<uint8_t>(m.type), p[0]);
  }
  for (const Bytes& p : all_commands()) {
    hl::Reply m;
    EXPECT_EQ(hl::parse_reply(p.data(), p.size(), &m).error, Error::UnknownType);
  }
  for (const Bytes& full : all_replies()) {
    for (size_t n = 1; n < full.size(); ++n) {
      hl::Reply m;
      EXPECT_EQ(hl::parse_reply(full.data(), n, &m).error, Error::BadLength) << int(full[0]) << " n " << n;
    }
  }
}

TEST(ParseCommand, FramedCommandSurvivesTheWholePath) {
  const Bytes wire = link_test::frame_of(payload_of(hl::TwistCmd{77, 0.3f, -0.1f, 0.05f}));
  hl::FrameDecoder d;
  const auto fed = link_test::feed_all(&d, wire);
  ASSERT_EQ(fed.frames.size(), 1u);
  hl::Command c;
  ASSERT_TRUE(hl::parse_command(fed.frames[0].data(), fed.frames[0].size(), &c).ok());
  ASSERT_EQ(c.type, MsgType::Twist);
  EXPECT_EQ(c.twist.seq, 77);
  EXPECT_EQ(c.twist.vx, 0.3f);
  EXPECT_EQ(c.twist.vy, -0.1f);
  EXPECT_EQ(c.twist.omega, 0.05f);
}
