#include <gtest/gtest.h>

#include <limits>

#include "htetro/link/replies.hpp"
#include "link_test_util.hpp"

using link_test::Bytes;
using link_test::payload_of;
namespace hl = htetro::link;
using hl::Error;

namespace {
template <typename M>
hl::ParseResult decode_into(const Bytes& p, M* out) {
  return hl::decode(p.data(), p.size(), out);
}
}  // namespace

TEST(Replies, HelloReplyRoundTrips) {
  const hl::HelloReply in{42, hl::kProtocolVersion, 1, 2, 3, 0xDEADBEEF, Error::Ok};
  const Bytes p = payload_of(in);
  ASSERT_EQ(p.size(), hl::kHelloReplySize);
  hl::HelloReply out{};
  ASSERT_TRUE(decode_into(p, &out).ok());
  EXPECT_EQ(out.seq, 42);
  EXPECT_EQ(out.protocol_version, hl::kProtocolVersion);
  EXPECT_EQ(out.fw_major, 1);
  EXPECT_EQ(out.fw_minor, 2);
  EXPECT_EQ(out.fw_patch, 3);
  EXPECT_EQ(out.build_id, 0xDEADBEEFu);
  EXPECT_EQ(out.status, Error::Ok);
  EXPECT_EQ(p, (Bytes{0x81, 42, 0, static_cast<uint8_t>(hl::kProtocolVersion), 0, 1, 2, 3, 0xEF, 0xBE, 0xAD,
                      0xDE, 0}));
}

TEST(Replies, HelloReplyWithAnUnknownStatusIsBadEnum) {
  Bytes p = payload_of(hl::HelloReply{1, 1, 0, 0, 0, 0, Error::VersionMismatch});
  p[12] = hl::kErrorCount;
  hl::HelloReply out{};
  const auto r = decode_into(p, &out);
  EXPECT_EQ(r.error, Error::BadEnum);
  EXPECT_EQ(r.detail, 12);
}

TEST(Replies, AckRoundTripsAndNamesACommandType) {
  hl::Ack out{};
  ASSERT_TRUE(decode_into(payload_of(hl::Ack{7, 0x05}), &out).ok());
  EXPECT_EQ(out.seq, 7);
  EXPECT_EQ(out.type, 0x05);
  EXPECT_EQ(decode_into(payload_of(hl::Ack{7, 0x85}), &out).error, Error::BadEnum);
  EXPECT_EQ(decode_into(payload_of(hl::Ack{7, 0x00}), &out).error, Error::BadEnum);
}

TEST(Replies, NackRoundTripsEveryErrorCode) {
  for (uint8_t e = 1; e < hl::kErrorCount; ++e) {
    hl::Nack out{};
    const Bytes p = payload_of(hl::Nack{300, 0x7E, static_cast<Error>(e), 9});
    ASSERT_EQ(p.size(), hl::kNackSize);
    ASSERT_TRUE(decode_into(p, &out).ok()) << int(e);
    EXPECT_EQ(out.seq, 300);
    EXPECT_EQ(out.type, 0x7E);
    EXPECT_EQ(out.error, static_cast<Error>(e));
    EXPECT_EQ(out.detail, 9);
  }
}

TEST(Replies, NackWithOkOrUnknownErrorIsBadEnum) {
  hl::Nack out{};
  EXPECT_EQ(decode_into(payload_of(hl::Nack{1, 2, Error::Ok, 0}), &out).error, Error::BadEnum);
  Bytes p = payload_of(hl::Nack{1, 2, Error::Busy, 0});
  p[4] = 0xFF;
  EXPECT_EQ(decode_into(p, &out).error, Error::BadEnum);
}

TEST(Replies, ParamValueRoundTripsAndRejectsUnknownIdsAndNaN) {
  hl::ParamValue out{};
  ASSERT_TRUE(decode_into(payload_of(hl::ParamValue{4, 14, 0.25f}), &out).ok());
  EXPECT_EQ(out.id, 14);
  EXPECT_EQ(out.value, 0.25f);
  EXPECT_EQ(decode_into(payload_of(hl::ParamValue{4, 99, 0.25f}), &out).error, Error::UnknownParam);
  EXPECT_EQ(
      decode_into(payload_of(hl::ParamValue{4, 3, std::numeric_limits<float>::quiet_NaN()}), &out).error,
      Error::NotFinite);
}

TEST(Replies, MakeNackCopiesTheParseResult) {
  const hl::ParseResult r{Error::OutOfRange, 0x02, 1234, 7};
  const hl::Nack n = hl::make_nack(r);
  EXPECT_EQ(n.seq, 1234);
  EXPECT_EQ(n.type, 0x02);
  EXPECT_EQ(n.error, Error::OutOfRange);
  EXPECT_EQ(n.detail, 7);
}

TEST(Replies, WrongLengthsAreBadLength) {
  Bytes p = payload_of(hl::Ack{1, 2});
  p.push_back(0);
  hl::Ack out{};
  const auto r = decode_into(p, &out);
  EXPECT_EQ(r.error, Error::BadLength);
  EXPECT_EQ(r.detail, hl::kAckSize);
}
