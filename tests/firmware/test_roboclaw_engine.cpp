// The non-blocking transaction engine against a scripted byte stream.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "drivers/crc16.hpp"
#include "drivers/roboclaw_engine.hpp"
#include "fake_hal.hpp"

using namespace htetro::fw;
using namespace htetro::fw::roboclaw;

namespace {

struct Outcome {
  uint8_t tag;
  TxStatus status;
  std::vector<uint8_t> data;
};

class Recorder : public ReplySink {
 public:
  void on_reply(uint8_t tag, TxStatus st, const uint8_t* d, uint8_t n) override {
    got.push_back({tag, st, std::vector<uint8_t>(d, d + n)});
  }
  std::vector<Outcome> got;
};

class EngineTest : public ::testing::Test {
 protected:
  EngineTest() : engine(line, clock) {}
  /// Polls while advancing the clock 1 ms a step, up to ms.
  void run_ms(uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      engine.poll();
      clock.advance_us(1000);
    }
    engine.poll();
  }
  /// Lets the line settle after a failed attempt (>= 2 byte times), then polls.
  void poll_after_gap() {
    clock.advance_us(200);
    engine.poll();
  }
  fake::ByteStream line;
  fake::Clock clock;
  Engine engine;
  Recorder rec;
  const std::vector<uint8_t> kCmd37 = {0x80, 0x25, 0x00, 0x00, 0x03, 0xE8,
                                       0xFF, 0xFF, 0xFC, 0x18, 0x82, 0x90};
  const std::vector<uint8_t> kEncReply = {0x00, 0x01, 0x86, 0xA0, 0xFF, 0xFF, 0xFF, 0xFB, 0xDA, 0x15};
};

}  // namespace

TEST_F(EngineTest, WriteIsSentByteExactAndAckCompletesIt) {
  ASSERT_TRUE(engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 7));
  engine.poll();
  EXPECT_EQ(line.tx, kCmd37);
  EXPECT_TRUE(rec.got.empty());  // non-blocking: no reply yet, poll returned
  line.push_rx({0xFF});
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].tag, 7);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
  EXPECT_TRUE(engine.idle());
}

TEST_F(EngineTest, ReadReplyDataIsDeliveredWithoutCrc) {
  engine.submit(read_encoders(0x80), &rec, 1);
  engine.poll();
  EXPECT_EQ(line.tx, (std::vector<uint8_t>{0x80, 0x4E}));
  line.push_rx(std::vector<uint8_t>(kEncReply.begin(), kEncReply.begin() + 5));
  engine.poll();
  EXPECT_TRUE(rec.got.empty());  // half a reply: still waiting
  line.push_rx(std::vector<uint8_t>(kEncReply.begin() + 5, kEncReply.end()));
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
  EXPECT_EQ(rec.got[0].data, std::vector<uint8_t>(kEncReply.begin(), kEncReply.begin() + 8));
}

TEST_F(EngineTest, NoReplyRetriesThreeTimesThenFails) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 2);
  run_ms(9);
  EXPECT_EQ(line.tx.size(), 12u);  // still within the first attempt's 10 ms + tx time
  run_ms(60);
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::NoReply);
  EXPECT_EQ(line.tx.size(), 36u);  // three attempts
  EXPECT_EQ(engine.retries(), 2);
  EXPECT_EQ(engine.failures(), 1);
}

TEST_F(EngineTest, BadCrcIsRetriedAndAGoodSecondReplySucceeds) {
  engine.submit(read_encoders(0x80), &rec, 3);
  engine.poll();
  std::vector<uint8_t> bad = kEncReply;
  bad.back() ^= 0xFF;
  line.push_rx(bad);
  engine.poll();  // bad CRC: settle before the resend
  EXPECT_EQ(line.tx, (std::vector<uint8_t>{0x80, 0x4E}));
  poll_after_gap();  // quiet for 2 byte times: drain, resend
  EXPECT_TRUE(rec.got.empty());
  EXPECT_EQ(line.tx, (std::vector<uint8_t>{0x80, 0x4E, 0x80, 0x4E}));
  line.push_rx(kEncReply);
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
  EXPECT_EQ(engine.retries(), 1);
}

TEST_F(EngineTest, PersistentBadCrcFails) {
  engine.submit(read_encoders(0x80), &rec, 3);
  std::vector<uint8_t> bad = kEncReply;
  bad[0] ^= 0x10;
  for (int i = 0; i < 3; ++i) {
    poll_after_gap();
    line.push_rx(bad);
    engine.poll();
  }
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::BadCrc);
  EXPECT_TRUE(rec.got[0].data.empty());
}

TEST_F(EngineTest, ShortReplyTimesOutAsShort) {
  engine.submit(read_encoders(0x80), &rec, 4);
  engine.poll();
  for (int i = 0; i < 3; ++i) {
    line.push_rx({0x00, 0x01, 0x86});
    run_ms(12);
  }
  run_ms(5);
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::ShortReply);
}

TEST_F(EngineTest, GarbageInsteadOfAckIsBadAck) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 5);
  for (int i = 0; i < 3; ++i) {
    poll_after_gap();
    line.push_rx({0x3C});
    engine.poll();
  }
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::BadAck);
}

TEST_F(EngineTest, StaleBytesAreDrainedBeforeEachAttempt) {
  line.push_rx({0x11, 0x22, 0x33});  // left over from an earlier exchange
  engine.submit(read_encoders(0x80), &rec, 6);
  engine.poll();
  EXPECT_TRUE(line.rx.empty());
  // Between retries: a bad reply, then its tail arrives late; none of it
  // may be taken as the retry's reply.
  std::vector<uint8_t> bad = kEncReply;
  bad.back() ^= 0xFF;
  line.push_rx(bad);
  engine.poll();               // BadCrc: settling
  line.push_rx({0x55, 0x66});  // late bytes of the failed attempt
  clock.advance_us(100);
  engine.poll();
  EXPECT_TRUE(line.rx.empty());
  EXPECT_EQ(line.tx.size(), 2u);  // not resent while bytes still come
  poll_after_gap();
  EXPECT_EQ(line.tx.size(), 4u);  // resent after the quiet gap
  EXPECT_TRUE(rec.got.empty());
  line.push_rx(kEncReply);
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
}

TEST_F(EngineTest, LateAckOfAFailedWriteIsNotCreditedToTheRetry) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 6);
  engine.poll();
  line.push_rx({0x3C});  // garbage instead of the ACK: BadAck
  engine.poll();
  line.push_rx({0xFF});  // ... and the late real ACK of that attempt, 0.1 ms later
  clock.advance_us(100);
  engine.poll();
  EXPECT_EQ(line.tx.size(), 12u);  // no resend while the line is still talking
  EXPECT_TRUE(line.rx.empty());    // the late byte was drained, not taken
  EXPECT_TRUE(rec.got.empty());
  poll_after_gap();  // quiet >= 2 byte times: resend
  EXPECT_EQ(line.tx.size(), 24u);
  EXPECT_TRUE(rec.got.empty());  // the retry has no ACK of its own yet
  line.push_rx({0xFF});
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
}

TEST_F(EngineTest, NoReplyWaitsTwelveMillisecondsOfQuietBeforeTheRetry) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 6);
  engine.poll();
  const uint32_t tx_end = clock.now_us + 12u * engine.config().byte_time_us;
  while (line.tx.size() == 12u && clock.now_us < 100000u) {
    clock.advance_us(100);
    engine.poll();
  }
  ASSERT_EQ(line.tx.size(), 24u);
  EXPECT_GE(clock.now_us - tx_end, Engine::kNoReplyGapUs);  // the unit has dropped any partial packet
  EXPECT_LE(clock.now_us - tx_end, Engine::kNoReplyGapUs + 200u);
}

TEST_F(EngineTest, PartialTransmitContinuesAsRingSpaceFrees) {
  line.tx_capacity = 5;
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 8);
  engine.poll();
  EXPECT_EQ(line.tx.size(), 5u);
  engine.poll();
  engine.poll();
  EXPECT_EQ(line.tx, kCmd37);
}

TEST_F(EngineTest, QueuedRequestsRunInOrder) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 1);
  engine.submit(read_encoders(0x80), &rec, 2);
  engine.poll();
  EXPECT_EQ(line.tx.size(), 12u);
  line.push_rx({0xFF});
  engine.poll();
  EXPECT_EQ(line.tx.size(), 14u);
  line.push_rx(kEncReply);
  engine.poll();
  ASSERT_EQ(rec.got.size(), 2u);
  EXPECT_EQ(rec.got[0].tag, 1);
  EXPECT_EQ(rec.got[1].tag, 2);
}

TEST_F(EngineTest, QueueFullIsRefused) {
  for (uint8_t i = 0; i < Engine::kQueueDepth; ++i) EXPECT_TRUE(engine.submit(read_battery(0x80), &rec, i));
  EXPECT_FALSE(engine.submit(read_battery(0x80), &rec, 99));
}

TEST_F(EngineTest, RefusedRequestsAreCounted) {
  EXPECT_EQ(engine.refused(), 0u);
  for (uint8_t i = 0; i < Engine::kQueueDepth; ++i) engine.submit(read_battery(0x80), &rec, i);
  EXPECT_EQ(engine.refused(), 0u);
  EXPECT_FALSE(engine.submit(read_battery(0x80), &rec, 99));
  EXPECT_FALSE(engine.submit(read_battery(0x80), &rec, 98));
  EXPECT_EQ(engine.refused(), 2u);
  EXPECT_TRUE(engine.submit(read_battery(0x80), &rec, 3));  // replaces a queued one: not refused
  EXPECT_EQ(engine.refused(), 2u);
}

TEST_F(EngineTest, VersionTextEndsAtLfNul) {
  engine.submit(read_version(0x80), &rec, 9);
  engine.poll();
  std::vector<uint8_t> text = {'v', '4', '.', '1', '\n', 0};
  std::vector<uint8_t> with_crc = text;
  // CRC over address, command, text.
  std::vector<uint8_t> all = {0x80, 21};
  all.insert(all.end(), text.begin(), text.end());
  const uint16_t crc = crc16_xmodem(all.data(), static_cast<uint16_t>(all.size()));
  with_crc.push_back(static_cast<uint8_t>(crc >> 8));
  with_crc.push_back(static_cast<uint8_t>(crc));
  line.push_rx(with_crc);
  engine.poll();
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
  EXPECT_EQ(rec.got[0].data, text);
}

TEST_F(EngineTest, EndlessTextOverflows) {
  engine.submit(read_version(0x80), &rec, 9);
  for (int a = 0; a < 3; ++a) {
    poll_after_gap();
    line.push_rx(std::vector<uint8_t>(60, 'x'));
    engine.poll();
  }
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Overflow);
}

TEST_F(EngineTest, CancelAddressDropsQueuedRequestsButNotTheOneInFlight) {
  engine.submit(read_encoders(0x81), &rec, 1);  // in flight after poll
  engine.submit(read_encoders(0x81), &rec, 2);
  engine.submit(read_encoders(0x80), &rec, 3);
  engine.submit(read_battery(0x81), &rec, 4);
  engine.poll();
  EXPECT_EQ(engine.cancel_address(0x81), 2);
  EXPECT_EQ(engine.pending(), 2);
  run_ms(40);  // 0x81 never answers; then 0x80's request goes out
  EXPECT_EQ(line.tx.back(), 0x4E);
  EXPECT_EQ(line.tx[line.tx.size() - 2], 0x80);
}

TEST_F(EngineTest, AQueuedRequestWithTheSameTagIsReplacedByTheNewerOne) {
  // In flight: tag 1. Queued: tag 2 (speeds 1000/-1000), then replaced by
  // speeds 500/-500 with the same tag: one packet, the newer values.
  ASSERT_TRUE(engine.submit(read_encoders(0x80), &rec, 1));
  engine.poll();  // tag 1 is sent and waits for its reply
  ASSERT_TRUE(engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 2));
  ASSERT_TRUE(engine.submit(drive_speeds(0x80, 500, -500), &rec, 2));
  EXPECT_EQ(engine.pending(), 2u);
  // A tag that is in flight is not replaced: a new request with it queues.
  ASSERT_TRUE(engine.submit(read_encoders(0x80), &rec, 1));
  EXPECT_EQ(engine.pending(), 3u);
  line.push_rx(kEncReply);
  engine.poll();
  const std::vector<uint8_t> sent(line.tx.begin() + 2, line.tx.end());
  const Request newer = drive_speeds(0x80, 500, -500);
  ASSERT_EQ(sent.size(), newer.length);
  EXPECT_TRUE(std::equal(sent.begin(), sent.end(), newer.bytes));
  // Stale commands cannot fill the queue: tag 2 (now in flight) once more
  // queues behind tag 1, and every later one replaces that queued copy.
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(engine.submit(drive_speeds(0x80, i, -i), &rec, 2));
  EXPECT_EQ(engine.pending(), 3u);
}

TEST_F(EngineTest, ClaimFillsTheQueueSlotInPlaceAndReplacesAWaitingOne) {
  // In flight: tag 1. A claimed slot filled in place is what goes out, and a
  // second claim of the same (sink, tag) returns that same waiting slot.
  ASSERT_TRUE(engine.submit(read_encoders(0x80), &rec, 1));
  engine.poll();
  Request* r = engine.claim(&rec, 2);
  ASSERT_NE(r, nullptr);
  fill_drive_speeds(r, 0x80, 7, 7);
  Request* again = engine.claim(&rec, 2);
  EXPECT_EQ(again, r);
  fill_drive_speeds(again, 0x80, 1000, -1000);
  EXPECT_EQ(engine.pending(), 2u);
  line.push_rx(kEncReply);
  engine.poll();
  EXPECT_EQ(std::vector<uint8_t>(line.tx.begin() + 2, line.tx.end()), kCmd37);
}

TEST_F(EngineTest, ClaimOnAFullQueueIsRefusedAndCounted) {
  for (uint8_t t = 0; t < Engine::kQueueDepth; ++t) ASSERT_NE(engine.claim(&rec, t), nullptr);
  EXPECT_EQ(engine.claim(&rec, 200), nullptr);
  EXPECT_EQ(engine.refused(), 1u);
  EXPECT_EQ(engine.pending(), Engine::kQueueDepth);
}

TEST_F(EngineTest, PollAtAnEarlierTimeNeverTimesOutAndStillTakesTheReply) {
  // The idle pass judges the timeout by the caller's now_us: a time at or
  // before the deadline does not fail the attempt, even when the clock is
  // past it; a reply that is in is taken whatever now_us says.
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 4);
  const uint32_t t0 = clock.micros();
  engine.poll();  // sent: waiting for the ACK
  clock.advance_us(50000);
  engine.poll_at(t0);
  EXPECT_TRUE(rec.got.empty());
  EXPECT_EQ(engine.retries(), 0);
  line.push_rx({0xFF});
  engine.poll_at(t0);
  ASSERT_EQ(rec.got.size(), 1u);
  EXPECT_EQ(rec.got[0].status, TxStatus::Ok);
}

TEST_F(EngineTest, PollAtPastTheDeadlineFailsTheSilentAttempt) {
  engine.submit(drive_speeds(0x80, 1000, -1000), &rec, 5);
  engine.poll();
  // 10 ms + 12 bytes x 87 us after the last byte entered the ring.
  clock.advance_us(10000 + 12 * 87 + 1);
  engine.poll_at(clock.micros());
  EXPECT_EQ(engine.retries(), 1);  // the first attempt failed (NoReply), a retry settles
  EXPECT_EQ(engine.last_error(), TxStatus::NoReply);
}
