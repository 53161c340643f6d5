// Non-blocking RoboClaw transaction engine: one per serial line.
//
// Requests are queued (fixed depth, static storage) and run one at a time.
// poll() never waits: it pushes request bytes into the UART's transmit ring
// as space allows, collects reply bytes as they arrive, and checks them. A
// reply is complete on a 0xFF ACK (writes), on reply_len data bytes plus CRC
// (reads), or on text ending LF NUL plus CRC (cmd 21). Anything else is a
// failed attempt: no byte before the timeout (NoReply), too few bytes
// (ShortReply), a CRC mismatch (BadCrc), a non-ACK byte (BadAck) or an
// overlong text (Overflow). A failed attempt is retried up to max_tries in
// all; stale received bytes are drained before every attempt. The final
// outcome goes to the request's ReplySink with the reply data (CRC removed).
//
// After a failed attempt (before the retry, or before the next request when
// it was the last try) the engine settles: it drains the line until it has
// been quiet for 2 byte times (a late reply or ACK of the failed attempt is
// thrown away, never credited to the next write), or for kNoReplyGapUs
// (12 ms) after the request's last byte when nothing came back, since a
// RoboClaw only drops a partly received packet after a 10 ms inter-byte gap.
//
// Timeout per attempt: reply_timeout_us (10 ms, the manual's advice) plus
// the time to clock the request out (length x byte_time_us), counted from
// the moment the last request byte entered the transmit ring.
#pragma once

#include <stdint.h>

#include "drivers/roboclaw_packet.hpp"
#include "hal/byte_stream.hpp"
#include "hal/clock.hpp"

namespace htetro {
namespace fw {
namespace roboclaw {

enum class TxStatus : uint8_t { Ok = 0, NoReply = 1, ShortReply = 2, BadCrc = 3, BadAck = 4, Overflow = 5 };

class ReplySink {
 public:
  /// Called from poll() once per request. data[0..n) is the reply data
  /// without CRC (empty for writes and failures).
  virtual void on_reply(uint8_t tag, TxStatus status, const uint8_t* data, uint8_t n) = 0;

 protected:
  ~ReplySink() = default;
};

struct EngineConfig {
  uint32_t reply_timeout_us = 10000;
  uint8_t max_tries = 3;
  uint16_t byte_time_us = 87;  ///< 10 bits at 115200 baud
};

class Engine {
 public:
  /// Five request kinds (speeds, failsafe, encoders, status, battery) for
  /// the two units a line serves by default: with submit()'s replacement of
  /// same-kind requests the queue cannot overflow. (Depth 6 overflowed on the
  /// AVR when one slow tick left a backlog, and a refused speed write latches
  /// a motor-bus fault.)
  static constexpr uint8_t kQueueDepth = 10;
  /// Line quiet time before the next attempt after a NoReply [us].
  static constexpr uint32_t kNoReplyGapUs = 12000;

  Engine(hal::ByteStream& line, hal::Clock& clock) : line_(line), clock_(clock) {}

  void configure(const EngineConfig& cfg) { cfg_ = cfg; }
  const EngineConfig& config() const { return cfg_; }

  /// Queues a request; false (and nothing queued) when the queue is full.
  /// max_tries != 0 overrides EngineConfig::max_tries for this request.
  /// A request whose (sink, tag) matches one still waiting in the queue (not
  /// in flight) replaces it in place: the latest speed command or read of a
  /// kind wins, so a line that falls behind (a long control tick on the AVR)
  /// sends fresh values instead of filling up with stale ones.
  bool submit(const Request& req, ReplySink* sink, uint8_t tag, uint8_t max_tries = 0);
  /// submit() without the copy: the queue slot the request of (sink, tag)
  /// goes to (the waiting one of that key, else a new one at the tail),
  /// for the caller to fill before the next poll() (roboclaw_packet.hpp's
  /// fill_* builders); nullptr (refused, counted) when the queue is full.
  Request* claim(ReplySink* sink, uint8_t tag, uint8_t max_tries = 0);
  /// Drops the queued (not in-flight) requests to address, without
  /// notifying their sinks; returns how many. Keeps a dead unit from
  /// starving the other units on its line.
  uint8_t cancel_address(uint8_t address);
  /// Advances the engine; call as often as possible. Never blocks.
  void poll() { poll_at(clock_.micros()); }
  /// poll() with the time read by the caller (now_us, at or before the
  /// call: MotorBus reads the clock once for both lines). The idle pass is
  /// inline and cheap: nothing queued, or a reply awaited with no byte in
  /// and its timeout not yet passed (by now_us) returns at once; anything
  /// else runs the state machine (step()), which reads the clock itself.
  /// Always inline (-Os would make it a call with register saves).
  __attribute__((always_inline)) void poll_at(uint32_t now_us) {
    if (state_ == State::Idle) {
      if (count_ == 0) return;
    } else if (state_ == State::Waiting && now_us - wait_start_us_ <= wait_us_ && line_.available() <= 0) {
      return;
    }
    step();
  }

  /// The engine's clock now [us].
  uint32_t now_us() const { return clock_.micros(); }

  /// Nothing queued and nothing to settle: poll() would return at once
  /// without reading the clock.
  bool quiescent() const { return state_ == State::Idle && count_ == 0; }

  /// Requests queued or in flight.
  uint8_t pending() const { return count_; }
  bool idle() const { return count_ == 0; }

  uint16_t retries() const { return retries_; }
  uint16_t failures() const { return failures_; }
  /// Requests refused by submit() because the queue was full, wraps.
  uint16_t refused() const { return refused_; }
  TxStatus last_error() const { return last_error_; }

 private:
  /// Queue slot of the i-th waiting request (i < kQueueDepth): a compare
  /// and a subtraction, not a % by 10 (a library division on the AVR, ~200
  /// cycles, up to 10 a submit).
  uint8_t slot(uint8_t i) const {
    const uint8_t k = static_cast<uint8_t>(head_ + i);
    return k >= kQueueDepth ? static_cast<uint8_t>(k - kQueueDepth) : k;
  }
  enum class State : uint8_t { Idle, Settling, Sending, Waiting };
  struct Slot {
    Request req;
    ReplySink* sink;
    uint8_t tag;
    uint8_t max_tries;  ///< 0: EngineConfig::max_tries
  };

  /// The state machine: what poll() did before its idle pass was inlined.
  void step();
  void begin_attempt();
  void fail_attempt(TxStatus st);
  /// Enters Settling after a failed attempt; then retries or goes Idle.
  void settle(TxStatus st, bool retry);
  void finish(TxStatus st, uint8_t data_len);
  /// Consumes one reply byte; true when the request finished or restarted.
  bool take_byte(uint8_t b);

  hal::ByteStream& line_;
  hal::Clock& clock_;
  EngineConfig cfg_;
  Slot queue_[kQueueDepth];
  uint8_t head_ = 0;
  uint8_t count_ = 0;
  State state_ = State::Idle;
  uint8_t sent_ = 0;
  uint8_t try_ = 0;
  uint8_t rx_[kMaxReply];
  uint8_t rx_len_ = 0;
  uint8_t text_end_ = 0;
  uint32_t wait_start_us_ = 0;
  uint32_t wait_us_ = 0;
  uint32_t quiet_since_us_ = 0;  ///< last byte on the line (rx, or estimated tx end)
  uint32_t gap_us_ = 0;          ///< Settling: quiet time required
  bool settle_retry_ = false;    ///< Settling: resend the head afterwards (else Idle)
  uint16_t retries_ = 0;
  uint16_t failures_ = 0;
  uint16_t refused_ = 0;
  TxStatus last_error_ = TxStatus::Ok;
};

}  // namespace roboclaw
}  // namespace fw
}  // namespace htetro
