// Byte-exact against independently computed vectors (protocol: docs/hardware.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "drivers/roboclaw_packet.hpp"

using namespace htetro::fw::roboclaw;

namespace {

std::vector<uint8_t> bytes(const Request& r) {
  return std::vector<uint8_t>(r.bytes, r.bytes + r.length);
}

}  // namespace

TEST(RoboClawPacket, DriveSpeedsCmd37Vector) {
  const Request r = drive_speeds(0x80, 1000, -1000);
  EXPECT_EQ(bytes(r),
            (std::vector<uint8_t>{0x80, 0x25, 0x00, 0x00, 0x03, 0xE8, 0xFF, 0xFF, 0xFC, 0x18, 0x82, 0x90}));
  EXPECT_EQ(r.kind, ReplyKind::Ack);
}

TEST(RoboClawPacket, DriveM1Cmd35Vector) {
  EXPECT_EQ(bytes(drive_speed_m1(0x80, 12000)),
            (std::vector<uint8_t>{0x80, 0x23, 0x00, 0x00, 0x2E, 0xE0, 0xEA, 0x81}));
}

TEST(RoboClawPacket, DriveAccelM1Cmd38Vector) {
  EXPECT_EQ(bytes(drive_accel_speed_m1(0x81, 10000, -2500)),
            (std::vector<uint8_t>{0x81, 0x26, 0x00, 0x00, 0x27, 0x10, 0xFF, 0xFF, 0xF6, 0x3C, 0x45, 0x6E}));
}

TEST(RoboClawPacket, ResetEncodersCmd20Vector) {
  EXPECT_EQ(bytes(reset_encoders(0x80)), (std::vector<uint8_t>{0x80, 0x14, 0x49, 0x2D}));
}

TEST(RoboClawPacket, SerialTimeoutCmd14Vector) {
  EXPECT_EQ(bytes(set_serial_timeout(0x80, 10)), (std::vector<uint8_t>{0x80, 0x0E, 0x0A, 0xB9, 0x1F}));
}

TEST(RoboClawPacket, SetVelocityPidCmd28Vector) {
  EXPECT_EQ(bytes(set_velocity_pid(0x80, 1, 0x4000, 0x10000, 0x8000, 44000)),
            (std::vector<uint8_t>{0x80, 0x1C, 0x00, 0x00, 0x40, 0x00, 0x00, 0x01, 0x00, 0x00,
                                  0x00, 0x00, 0x80, 0x00, 0x00, 0x00, 0xAB, 0xE0, 0x26, 0xFA}));
}

TEST(RoboClawPacket, OtherWritesHaveTheirCommandAndLength) {
  EXPECT_EQ(drive_speed_m2(0x82, 1).bytes[1], 36);
  EXPECT_EQ(drive_accel_speed_m2(0x82, 1, 1).bytes[1], 39);
  const Request r40 = drive_accel_speeds(0x83, 1, 2, 3);
  EXPECT_EQ(r40.bytes[1], 40);
  EXPECT_EQ(r40.length, 16);
}

TEST(RoboClawPacket, ReadRequestsAreAddressAndCommandOnly) {
  const Request r = read_encoders(0x80);
  EXPECT_EQ(bytes(r), (std::vector<uint8_t>{0x80, 0x4E}));
  EXPECT_EQ(r.kind, ReplyKind::Fixed);
  EXPECT_EQ(r.reply_len, 8);
  EXPECT_EQ(read_encoder(0x80, 1).reply_len, 5);
  EXPECT_EQ(read_encoder(0x80, 2).bytes[1], 17);
  EXPECT_EQ(read_speed(0x80, 1).bytes[1], 18);
  EXPECT_EQ(read_speed(0x80, 2).bytes[1], 19);
  EXPECT_EQ(read_speeds(0x80).bytes[1], 79);
  EXPECT_EQ(read_battery(0x80).reply_len, 2);
  EXPECT_EQ(read_status(0x80, 2).reply_len, 2);
  EXPECT_EQ(read_status(0x80, 4).reply_len, 4);
  EXPECT_EQ(read_version(0x80).kind, ReplyKind::Text);
}

TEST(RoboClawPacket, ReadEncoderM1Replies) {
  const Request r = read_encoder(0x80, 1);
  const uint8_t a[] = {0x00, 0x00, 0x12, 0x34, 0x00, 0x55, 0x2F};
  ASSERT_TRUE(reply_crc_ok(r, a, 7));
  EXPECT_EQ(be_s32(a), 4660);
  EXPECT_EQ(a[4], 0);
  const uint8_t b[] = {0xFF, 0xFF, 0xFF, 0xFF, 0x02, 0x4C, 0xAF};
  ASSERT_TRUE(reply_crc_ok(r, b, 7));
  EXPECT_EQ(be_s32(b), -1);
  EXPECT_EQ(b[4], 2);
}

TEST(RoboClawPacket, ReadEncodersCmd78Reply) {
  const uint8_t a[] = {0x00, 0x01, 0x86, 0xA0, 0xFF, 0xFF, 0xFF, 0xFB, 0xDA, 0x15};
  ASSERT_TRUE(reply_crc_ok(read_encoders(0x80), a, 10));
  EXPECT_EQ(be_s32(a), 100000);
  EXPECT_EQ(be_s32(a + 4), -5);
}

TEST(RoboClawPacket, BatteryCurrentsAndStatusReplies) {
  const uint8_t bat[] = {0x00, 0x78, 0xC8, 0x65};
  ASSERT_TRUE(reply_crc_ok(read_battery(0x80), bat, 4));
  EXPECT_EQ(be_u16(bat), 120);  // 12.0 V
  const uint8_t cur[] = {0x00, 0x96, 0xFF, 0xEC, 0x0C, 0x1B};
  ASSERT_TRUE(reply_crc_ok(make_read(0x82, 49, 4), cur, 6));
  EXPECT_EQ(static_cast<int16_t>(be_u16(cur)), 150);
  EXPECT_EQ(static_cast<int16_t>(be_u16(cur + 2)), -20);
  const uint8_t st[] = {0x00, 0x00, 0x00, 0x00, 0x87, 0xBC};
  ASSERT_TRUE(reply_crc_ok(read_status(0x80, 4), st, 6));
  EXPECT_EQ(be_u32(st), 0u);
}

TEST(RoboClawPacket, ReplyCrcCoversAddressAndCommand) {
  const uint8_t a[] = {0x00, 0x00, 0x12, 0x34, 0x00, 0x55, 0x2F};
  EXPECT_FALSE(reply_crc_ok(read_encoder(0x81, 1), a, 7));  // other address
  EXPECT_FALSE(reply_crc_ok(read_encoder(0x80, 2), a, 7));  // other command
  uint8_t bad[7];
  for (int i = 0; i < 7; ++i) bad[i] = a[i];
  bad[6] ^= 1;
  EXPECT_FALSE(reply_crc_ok(read_encoder(0x80, 1), bad, 7));
  EXPECT_FALSE(reply_crc_ok(read_encoder(0x80, 1), a, 1));
}

TEST(RoboClawPacket, InPlaceBuildersOverwriteEveryFieldTheyOwn) {
  // A slot that held another request (every byte 0xAA) ends up exactly as
  // the by-value builders and the RoboClaw vectors say.
  Request r;
  std::fill(reinterpret_cast<uint8_t*>(&r), reinterpret_cast<uint8_t*>(&r) + sizeof r, 0xAA);
  fill_drive_speeds(&r, 0x80, 1000, -1000);
  EXPECT_EQ(bytes(r),
            (std::vector<uint8_t>{0x80, 0x25, 0x00, 0x00, 0x03, 0xE8, 0xFF, 0xFF, 0xFC, 0x18, 0x82, 0x90}));
  EXPECT_EQ(r.kind, ReplyKind::Ack);
  EXPECT_EQ(r.reply_len, 0);
  const uint8_t ten = 10;
  fill_write(&r, 0x80, kSetSerialTimeout, &ten, 1);
  EXPECT_EQ(bytes(r), (std::vector<uint8_t>{0x80, 0x0E, 0x0A, 0xB9, 0x1F}));
  EXPECT_EQ(r.kind, ReplyKind::Ack);
  fill_read(&r, 0x80, kReadEncoders, 8);
  EXPECT_EQ(bytes(r), (std::vector<uint8_t>{0x80, 0x4E}));
  EXPECT_EQ(r.kind, ReplyKind::Fixed);
  EXPECT_EQ(r.reply_len, 8);
  fill_read(&r, 0x81, kReadStatus, status_reply_len(2));
  EXPECT_EQ(r.reply_len, 2);
  EXPECT_EQ(status_reply_len(4), 4);
  EXPECT_EQ(status_reply_len(3), 4);
}
