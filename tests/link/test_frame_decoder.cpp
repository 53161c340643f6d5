#include <gtest/gtest.h>

#include <random>

#include "htetro/link/frame_decoder.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::concat;
using link_test::feed_all;
using link_test::frame_of;
namespace hl = htetro::link;
using hl::FrameStatus;

namespace {
const Bytes kPayloadA{0x02, 0x00, 0x07, 0x00, 0x00, 0x80, 0x3E, 0x11, 0x00, 0x00};
const Bytes kPayloadB{0x04, 0x09, 0x00};
}  // namespace

TEST(FrameDecoder, DecodesOneFrame) {
  hl::FrameDecoder d;
  const auto fed = feed_all(&d, frame_of(kPayloadA));
  ASSERT_EQ(fed.frames.size(), 1u);
  EXPECT_EQ(fed.frames[0], kPayloadA);
  EXPECT_EQ(d.counters().frames_ok, 1);
}

TEST(FrameDecoder, BackToBackFramesAndIdleDelimiters) {
  hl::FrameDecoder d;
  const Bytes wire = concat(concat(Bytes{0, 0}, frame_of(kPayloadA)), concat(frame_of(kPayloadB), Bytes{0}));
  const auto fed = feed_all(&d, wire);
  ASSERT_EQ(fed.frames.size(), 2u);
  EXPECT_EQ(fed.frames[0], kPayloadA);
  EXPECT_EQ(fed.frames[1], kPayloadB);
  EXPECT_EQ(fed.events, (std::vector<FrameStatus>{FrameStatus::Idle, FrameStatus::Idle, FrameStatus::Frame,
                                                  FrameStatus::Frame, FrameStatus::Idle}));
  EXPECT_EQ(d.counters().bad_frame + d.counters().bad_crc + d.counters().overlong, 0);
}

TEST(FrameDecoder, SplitReadsAtEveryPositionGiveTheSameFrames) {
  const Bytes wire = concat(frame_of(kPayloadA), frame_of(kPayloadB));
  for (size_t cut = 0; cut <= wire.size(); ++cut) {
    hl::FrameDecoder d;
    link_test::Fed fed;
    link_test::feed(&d, Bytes(wire.begin(), wire.begin() + static_cast<long>(cut)), &fed);
    link_test::feed(&d, Bytes(wire.begin() + static_cast<long>(cut), wire.end()), &fed);
    ASSERT_EQ(fed.frames.size(), 2u) << cut;
    EXPECT_EQ(fed.frames[0], kPayloadA);
    EXPECT_EQ(fed.frames[1], kPayloadB);
  }
}

TEST(FrameDecoder, GarbageBeforeAFrameIsOneBadFrameThenResyncs) {
  hl::FrameDecoder d;
  const Bytes wire = concat(Bytes{0x55, 0x13, 0xFE, 0x01, 0x00}, frame_of(kPayloadB));
  const auto fed = feed_all(&d, wire);
  ASSERT_EQ(fed.frames.size(), 1u);
  EXPECT_EQ(fed.frames[0], kPayloadB);
  EXPECT_EQ(fed.events.front() == FrameStatus::BadFrame || fed.events.front() == FrameStatus::BadCrc, true);
  EXPECT_EQ(d.counters().bad_frame + d.counters().bad_crc, 1);
}

TEST(FrameDecoder, TruncatedFrameIsDroppedAndTheNextOneDecodes) {
  const Bytes full = frame_of(kPayloadA);
  for (size_t keep = 1; keep + 1 < full.size(); ++keep) {
    hl::FrameDecoder d;
    Bytes wire(full.begin(), full.begin() + static_cast<long>(keep));
    wire.push_back(0x00);  // the line went quiet, then a delimiter
    wire = concat(wire, frame_of(kPayloadB));
    const auto fed = feed_all(&d, wire);
    ASSERT_EQ(fed.frames.size(), 1u) << keep;
    EXPECT_EQ(fed.frames[0], kPayloadB);
    EXPECT_EQ(d.counters().bad_frame + d.counters().bad_crc, 1) << keep;
  }
}

TEST(FrameDecoder, TooShortFrameIsBadFrame) {
  hl::FrameDecoder d;
  const auto fed = feed_all(&d, Bytes{0x03, 0x04, 0x05, 0x00});  // 2 decoded bytes: no room for type + CRC
  EXPECT_EQ(fed.events, std::vector<FrameStatus>{FrameStatus::BadFrame});
  EXPECT_EQ(d.counters().bad_frame, 1);
}

TEST(FrameDecoder, EverySingleBitFlipIsRejected) {
  const Bytes good = frame_of(kPayloadA);
  for (size_t i = 0; i + 1 < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes wire = good;
      wire[i] = static_cast<uint8_t>(wire[i] ^ (1u << bit));
      hl::FrameDecoder d;
      const auto fed = feed_all(&d, concat(wire, frame_of(kPayloadB)));
      // The corrupted frame never comes out; the following one always does.
      ASSERT_GE(fed.frames.size(), 1u) << i << ":" << bit;
      for (const Bytes& f : fed.frames) EXPECT_TRUE(f == kPayloadB) << "byte " << i << " bit " << bit;
      EXPECT_EQ(fed.frames.back(), kPayloadB);
    }
  }
}

TEST(FrameDecoder, OverlongFrameIsCountedDroppedAndTheNextDecodes) {
  hl::FrameDecoder d;
  Bytes wire(hl::kMaxRawFrame + 40, 0x42);
  wire.push_back(0x00);
  wire = concat(wire, frame_of(kPayloadB));
  const auto fed = feed_all(&d, wire);
  EXPECT_EQ(fed.events.front(), FrameStatus::Overlong);
  ASSERT_EQ(fed.frames.size(), 1u);
  EXPECT_EQ(fed.frames[0], kPayloadB);
  EXPECT_EQ(d.counters().overlong, 1);
}

TEST(FrameDecoder, LargestPayloadFitsAndOneMoreByteIsOverlong) {
  hl::FrameDecoder d;
  Bytes payload(hl::kMaxPayload, 0x5A);
  auto fed = feed_all(&d, frame_of(payload));
  ASSERT_EQ(fed.frames.size(), 1u);
  EXPECT_EQ(fed.frames[0], payload);
  // Hand-build a COBS frame one byte longer than the buffer (no valid CRC needed).
  Bytes wire;
  wire.push_back(static_cast<uint8_t>(hl::kMaxRawFrame + 2));
  for (size_t i = 0; i < hl::kMaxRawFrame + 1; ++i) wire.push_back(0x33);
  wire.push_back(0x00);
  fed = feed_all(&d, wire);
  EXPECT_EQ(fed.events, std::vector<FrameStatus>{FrameStatus::Overlong});
}

TEST(FrameDecoder, RandomNoiseBetweenFramesLosesNoFrame) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 200);
  hl::FrameDecoder d;
  link_test::Fed fed;
  std::vector<Bytes> sent;
  for (int k = 0; k < 300; ++k) {
    Bytes noise(static_cast<size_t>(len(rng)));
    for (uint8_t& b : noise) b = static_cast<uint8_t>(byte(rng));
    noise.push_back(0x00);  // noise ends at some delimiter (the next frame's leading one)
    link_test::feed(&d, noise, &fed);
    const size_t before = fed.frames.size();
    Bytes payload(1 + static_cast<size_t>(k) % hl::kMaxPayload);
    for (uint8_t& b : payload) b = static_cast<uint8_t>(byte(rng));
    link_test::feed(&d, frame_of(payload), &fed);
    ASSERT_EQ(fed.frames.size(), before + 1) << k;
    EXPECT_EQ(fed.frames.back(), payload);
  }
}

TEST(FrameDecoder, RestartDropsAPartialFrame) {
  hl::FrameDecoder d;
  const Bytes full = frame_of(kPayloadA);
  for (size_t i = 0; i < 5; ++i) d.feed(full[i]);
  d.restart();
  const auto fed = feed_all(&d, frame_of(kPayloadB));
  ASSERT_EQ(fed.frames.size(), 1u);
  EXPECT_EQ(fed.frames[0], kPayloadB);
  EXPECT_EQ(d.counters().bad_frame + d.counters().bad_crc, 0);
}
