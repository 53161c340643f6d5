// AMT20x protocol, byte by byte.
#include <gtest/gtest.h>

#include "drivers/amt20x.hpp"
#include "fake_hal.hpp"

using namespace htetro::fw;

namespace {

class Amt20xTest : public ::testing::Test {
 protected:
  Amt20xTest() : enc(spi, clock) {}
  fake::Spi spi;
  fake::Clock clock;
  Amt20x enc;
};

}  // namespace

TEST_F(Amt20xTest, ReadWaitsForEchoThenReadsMsbLsb) {
  spi.script(2, {0xA5, 0xA5, 0x10, 0xFC, 0x34});  // busy, busy, echo, MSB (upper nibble junk), LSB
  uint16_t c = 0;
  ASSERT_EQ(enc.read(2, &c), EncoderStatus::Ok);
  EXPECT_EQ(c, 0x0C34);
  EXPECT_EQ(spi.sent(2), (std::vector<uint8_t>{0x10, 0x00, 0x00, 0x00, 0x00}));
  ASSERT_EQ(spi.log.front().kind, fake::Spi::Event::Begin);
  EXPECT_EQ(spi.log.front().cs, 2);
  EXPECT_EQ(spi.log.front().out, 0);  // SPI mode 0
  EXPECT_EQ(spi.log.back().kind, fake::Spi::Event::End);
  EXPECT_EQ(clock.now_us, 5u * Amt20x::kByteGapUs);  // 20 us after every byte
}

TEST_F(Amt20xTest, StaleRdPosOnTheCommandByteIsNotTheEcho) {
  // 0x10 clocked in while rd_pos goes out is left over, not the echo; the
  // echo comes on the first NOP, then MSB, LSB.
  spi.script(0, {0x10, 0x10, 0x01, 0x23});
  uint16_t c = 1;
  ASSERT_EQ(enc.read(0, &c), EncoderStatus::Ok);
  EXPECT_EQ(c, 0x0123);
  EXPECT_EQ(spi.sent(0), (std::vector<uint8_t>{0x10, 0x00, 0x00, 0x00}));
}

TEST_F(Amt20xTest, StaleRdPosThenBusyWaitsForTheRealEcho) {
  spi.script(0, {0x10, 0xA5, 0x10, 0xFC, 0x34});
  uint16_t c = 1;
  ASSERT_EQ(enc.read(0, &c), EncoderStatus::Ok);
  EXPECT_EQ(c, 0x0C34);
  EXPECT_EQ(spi.sent(0).size(), 5u);
}

TEST_F(Amt20xTest, StaleZeroDoneOnTheSetZeroByteIsNotTheReply) {
  spi.script(1, {0x80});
  spi.idle_reply = 0xA5;  // then busy forever
  EXPECT_EQ(enc.set_zero(1), EncoderStatus::Timeout);
}

TEST_F(Amt20xTest, EchoThatNeverComesTimesOutBounded) {
  spi.idle_reply = 0xA5;  // busy forever
  uint16_t c = 1234;
  EXPECT_EQ(enc.read(1, &c), EncoderStatus::Timeout);
  EXPECT_EQ(c, 1234);  // untouched
  EXPECT_EQ(spi.sent(1).size(), 1u + Amt20x::kMaxPolls);
  EXPECT_EQ(spi.log.back().kind, fake::Spi::Event::End);  // chip select released
}

TEST_F(Amt20xTest, GarbageRepliesAlsoTimeOut) {
  spi.idle_reply = 0x00;
  uint16_t c = 0;
  EXPECT_EQ(enc.read(3, &c), EncoderStatus::Timeout);
}

TEST_F(Amt20xTest, SetZeroWaitsFor0x80) {
  spi.script(1, {0xA5, 0xA5, 0x80});
  EXPECT_EQ(enc.set_zero(1), EncoderStatus::Ok);
  EXPECT_EQ(spi.sent(1), (std::vector<uint8_t>{0x70, 0x00, 0x00}));
  spi.idle_reply = 0xA5;
  EXPECT_EQ(enc.set_zero(1), EncoderStatus::Timeout);
}

TEST_F(Amt20xTest, BadModuleRejected) {
  uint16_t c;
  EXPECT_EQ(enc.read(4, &c), EncoderStatus::BadModule);
  EXPECT_TRUE(spi.log.empty());
}
