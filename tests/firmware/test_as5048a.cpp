// AS5048A protocol, frame by frame (16-bit frames, MSB first, SPI mode 1).
#include <gtest/gtest.h>

#include "drivers/as5048a.hpp"
#include "fake_hal.hpp"

using namespace htetro::fw;

namespace {

uint16_t with_parity(uint16_t w) {
  w &= 0x7FFF;
  return As5048a::parity_even(w) ? w : static_cast<uint16_t>(w | 0x8000);
}

std::vector<uint8_t> frames(std::initializer_list<uint16_t> ws) {
  std::vector<uint8_t> out;
  for (uint16_t w : ws) {
    out.push_back(static_cast<uint8_t>(w >> 8));
    out.push_back(static_cast<uint8_t>(w));
  }
  return out;
}

const uint16_t kDiagOk = with_parity(As5048a::kOcf | 0x40);  // OCF, AGC 0x40

class As5048aTest : public ::testing::Test {
 protected:
  As5048aTest() : enc(spi) {}
  fake::Spi spi;
  As5048a enc;
};

}  // namespace

TEST(As5048aParity, CommandFramesOfTheDatasheet) {
  for (uint16_t w : std::initializer_list<uint16_t>{0xFFFF, 0x7FFD, 0x4001, 0xC000})
    EXPECT_TRUE(As5048a::parity_even(w)) << std::hex << w;
  EXPECT_FALSE(As5048a::parity_even(0x7FFF));
}

TEST_F(As5048aTest, ReadAngleSendsAngleDiagNopAndChecksDiagnostics) {
  spi.script(1, frames({0x0000, with_parity(0x1234), kDiagOk}));
  uint16_t c = 0;
  ASSERT_EQ(enc.read(1, &c), EncoderStatus::Ok);
  EXPECT_EQ(c, 0x1234);
  EXPECT_EQ(spi.sent(1), frames({0xFFFF, 0x7FFD, 0xC000}));
  int begins = 0;
  for (const auto& e : spi.log) {
    if (e.kind == fake::Spi::Event::Begin) {
      ++begins;
      EXPECT_EQ(e.out, 1);  // mode 1
    }
  }
  EXPECT_EQ(begins, 3);  // chip select toggled between frames
}

TEST_F(As5048aTest, ParityErrorIsReported) {
  spi.script(0, frames({0x0000, static_cast<uint16_t>(with_parity(0x1234) ^ 0x0001), kDiagOk}));
  uint16_t c = 0;
  EXPECT_EQ(enc.read(0, &c), EncoderStatus::Parity);
}

TEST_F(As5048aTest, ErrorFlagClearsAndReadsTheErrorRegister) {
  spi.script(2, frames({0x0000, with_parity(0x4000 | 0x0100), kDiagOk, 0x0000, with_parity(0x0004)}));
  uint16_t c = 0;
  EXPECT_EQ(enc.read(2, &c), EncoderStatus::ErrorFlag);
  EXPECT_EQ(spi.sent(2), frames({0xFFFF, 0x7FFD, 0xC000, 0x4001, 0xC000}));
  EXPECT_EQ(enc.last_error_register(), 0x0004);  // parity error bit
}

TEST_F(As5048aTest, OffsetCompensationNotFinished) {
  spi.script(0, frames({0x0000, with_parity(0x0100), with_parity(0x0040)}));
  uint16_t c = 0;
  EXPECT_EQ(enc.read(0, &c), EncoderStatus::NotReady);
}

TEST_F(As5048aTest, CordicOverflow) {
  spi.script(0, frames({0x0000, with_parity(0x0100), with_parity(As5048a::kOcf | As5048a::kCof)}));
  uint16_t c = 0;
  EXPECT_EQ(enc.read(0, &c), EncoderStatus::Overflow);
}

TEST_F(As5048aTest, EitherCompBitIsAMagnetFault) {
  for (uint16_t bit : {As5048a::kCompLow, As5048a::kCompHigh}) {
    spi.script(3, frames({0x0000, with_parity(0x0100), with_parity(As5048a::kOcf | bit)}));
    uint16_t c = 0;
    EXPECT_EQ(enc.read(3, &c), EncoderStatus::MagnetField);
  }
}

TEST_F(As5048aTest, NoDeviceReadsAllOnesWhichFailsTheDiagnostics) {
  spi.idle_reply = 0xFF;  // MISO floating high: EF set in every word
  uint16_t c = 0;
  EXPECT_NE(enc.read(0, &c), EncoderStatus::Ok);
}
