#include <gtest/gtest.h>

#include "htetro/link/frame_encoder.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::frame_of;
namespace hl = htetro::link;

// Expected bytes computed with an independent Python COBS + CRC-16 reference.
TEST(FrameEncoder, StopFrameIsByteExact) {
  EXPECT_EQ(frame_of({0x04, 0x01, 0x00}), (Bytes{0x03, 0x04, 0x01, 0x03, 0x6D, 0x23, 0x00}));
}

TEST(FrameEncoder, TwistFrameIsByteExact) {
  const Bytes payload{0x02, 0x34, 0x12, 0x00, 0x00, 0x80, 0x3E, 0x00,
                      0x00, 0x00, 0xBF, 0x00, 0x00, 0x80, 0x3F};
  EXPECT_EQ(frame_of(payload), (Bytes{0x04, 0x02, 0x34, 0x12, 0x01, 0x03, 0x80, 0x3E, 0x01, 0x01, 0x02, 0xBF,
                                      0x01, 0x05, 0x80, 0x3F, 0x57, 0xCD, 0x00}));
}

TEST(FrameEncoder, OutputHasNoZeroBeforeTheDelimiter) {
  Bytes payload(hl::kMaxPayload, 0x00);
  const Bytes f = frame_of(payload);
  ASSERT_FALSE(f.empty());
  EXPECT_EQ(f.back(), 0x00);
  for (size_t i = 0; i + 1 < f.size(); ++i) EXPECT_NE(f[i], 0x00) << "at " << i;
}

TEST(FrameEncoder, WorstCaseSizeBoundHolds) {
  for (size_t n = 1; n <= hl::kMaxPayload; ++n) {
    Bytes zeros(n, 0x00), ones(n, 0x11);
    EXPECT_LE(frame_of(zeros).size(), hl::max_wire_size(n));
    EXPECT_EQ(frame_of(ones).size(), hl::max_wire_size(n)) << n;  // no zeros: exactly the bound below 254
  }
}

TEST(FrameEncoder, RefusesEmptyAndOversizePayloads) {
  uint8_t out[hl::kMaxWireFrame + 8];
  uint8_t payload[hl::kMaxPayload + 1] = {1};
  EXPECT_EQ(hl::encode_frame(payload, 0, out, sizeof out), 0u);
  EXPECT_EQ(hl::encode_frame(payload, hl::kMaxPayload + 1, out, sizeof out), 0u);
  EXPECT_GT(hl::encode_frame(payload, hl::kMaxPayload, out, sizeof out), 0u);
}

TEST(FrameEncoder, TooSmallBufferReturnsZeroAndStaysInBounds) {
  const uint8_t payload[5] = {0x01, 0x02, 0x00, 0x03, 0x04};
  const size_t need = frame_of(Bytes(payload, payload + 5)).size();
  for (size_t cap = 0; cap < need; ++cap) {
    uint8_t out[32];
    for (uint8_t& b : out) b = 0xAA;
    EXPECT_EQ(hl::encode_frame(payload, 5, out, cap), 0u) << cap;
    for (size_t i = cap; i < sizeof out; ++i) EXPECT_EQ(out[i], 0xAA) << "cap " << cap << " wrote at " << i;
  }
  uint8_t out[32];
  EXPECT_EQ(hl::encode_frame(payload, 5, out, need), need);
}

// The ring encoder writes encode_frame's bytes from any head, wrapping at 256,
// and touches nothing outside the frame (random payloads, every head, zeros
// at random places so COBS blocks end everywhere, the ring's end included).
TEST(FrameEncoder, RingFramesEqualEncodeFrameFromEveryHead) {
  uint32_t seed = 12345u;
  auto next = [&seed]() {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<uint8_t>(seed >> 24);
  };
  for (size_t head = 0; head < 256; ++head) {
    for (int rep = 0; rep < 4; ++rep) {
      const size_t n = 1u + next() % hl::kMaxPayload;
      uint8_t payload[hl::kMaxPayload];
      const uint8_t zero_every = static_cast<uint8_t>(1 + next() % 8);
      for (size_t i = 0; i < n; ++i) payload[i] = (next() % zero_every == 0) ? 0 : next();
      uint8_t flat[hl::kMaxWireFrame];
      const size_t want = hl::encode_frame(payload, n, flat, sizeof flat);
      ASSERT_EQ(want, hl::max_wire_size(n));
      uint8_t ring[256];
      for (uint8_t& b : ring) b = 0xA5;
      ASSERT_EQ(hl::encode_frame_ring(payload, n, ring, static_cast<uint8_t>(head)), want);
      for (size_t i = 0; i < want; ++i)
        ASSERT_EQ(ring[(head + i) & 0xFF], flat[i]) << "head " << head << " n " << n << " byte " << i;
      for (size_t i = want; i < 256; ++i) ASSERT_EQ(ring[(head + i) & 0xFF], 0xA5) << "wrote past the frame";
    }
  }
}

TEST(FrameEncoder, RingEncoderRefusesEmptyAndOversizePayloads) {
  uint8_t ring[256] = {};
  uint8_t payload[hl::kMaxPayload + 1] = {1};
  EXPECT_EQ(hl::encode_frame_ring(payload, 0, ring, 250), 0u);
  EXPECT_EQ(hl::encode_frame_ring(payload, hl::kMaxPayload + 1, ring, 250), 0u);
  for (uint8_t b : ring) EXPECT_EQ(b, 0);
}
