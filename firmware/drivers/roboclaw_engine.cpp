#include "drivers/roboclaw_engine.hpp"

namespace htetro {
namespace fw {
namespace roboclaw {

constexpr uint8_t Engine::kQueueDepth;
constexpr uint32_t Engine::kNoReplyGapUs;

bool Engine::submit(const Request& req, ReplySink* sink, uint8_t tag, uint8_t max_tries) {
  Request* r = claim(sink, tag, max_tries);
  if (!r) return false;
  *r = req;
  return true;
}

Request* Engine::claim(ReplySink* sink, uint8_t tag, uint8_t max_tries) {
  // The head is in flight unless the engine is Idle or settling before going Idle.
  const uint8_t first = (state_ == State::Idle || (state_ == State::Settling && !settle_retry_)) ? 0 : 1;
  for (uint8_t i = first; i < count_; ++i) {
    Slot& q = queue_[slot(i)];
    if (q.sink == sink && q.tag == tag) {
      q.max_tries = max_tries;
      return &q.req;
    }
  }
  if (count_ >= kQueueDepth) {
    ++refused_;
    return nullptr;
  }
  Slot& s = queue_[slot(count_)];
  s.sink = sink;
  s.tag = tag;
  s.max_tries = max_tries;
  ++count_;
  return &s.req;
}

uint8_t Engine::cancel_address(uint8_t address) {
  // keep the one in flight (a retry being settled counts as in flight)
  const uint8_t first = (state_ == State::Idle || (state_ == State::Settling && !settle_retry_)) ? 0 : 1;
  uint8_t kept = first;
  uint8_t dropped = 0;
  for (uint8_t i = first; i < count_; ++i) {
    const Slot s = queue_[slot(i)];
    if (s.req.bytes[0] == address) {
      ++dropped;
    } else {
      queue_[slot(kept)] = s;
      ++kept;
    }
  }
  count_ = kept;
  return dropped;
}

void Engine::begin_attempt() {
  while (line_.read() >= 0) {
  }  // drain stale bytes (the vendor library's old retry bug)
  sent_ = 0;
  rx_len_ = 0;
  text_end_ = 0;
  state_ = State::Sending;
}

void Engine::fail_attempt(TxStatus st) {
  last_error_ = st;
  const uint8_t tries = queue_[head_].max_tries ? queue_[head_].max_tries : cfg_.max_tries;
  if (try_ < tries) {
    ++try_;
    ++retries_;
    settle(st, true);
  } else {
    finish(st, 0);
  }
}

void Engine::settle(TxStatus st, bool retry) {
  gap_us_ = st == TxStatus::NoReply ? kNoReplyGapUs : 2u * cfg_.byte_time_us;
  settle_retry_ = retry;
  state_ = State::Settling;
}

void Engine::finish(TxStatus st, uint8_t data_len) {
  const Slot done = queue_[head_];
  head_ = slot(1);
  --count_;
  state_ = State::Idle;
  if (st != TxStatus::Ok) settle(st, false);  // before the next request too
  if (st != TxStatus::Ok) ++failures_;
  if (done.sink) done.sink->on_reply(done.tag, st, rx_, st == TxStatus::Ok ? data_len : 0);
}

bool Engine::take_byte(uint8_t b) {
  const Request& req = queue_[head_].req;
  if (req.kind == ReplyKind::Ack) {
    if (b == kAck) {
      finish(TxStatus::Ok, 0);
    } else {
      fail_attempt(TxStatus::BadAck);
    }
    return true;
  }
  if (rx_len_ >= kMaxReply) {
    fail_attempt(TxStatus::Overflow);
    return true;
  }
  rx_[rx_len_++] = b;
  uint8_t data_len = 0;
  if (req.kind == ReplyKind::Fixed) {
    if (rx_len_ < req.reply_len + 2) return false;
    data_len = req.reply_len;
  } else {
    if (text_end_ == 0) {
      if (b == 0 && rx_len_ >= 2 && rx_[rx_len_ - 2] == '\n') {
        text_end_ = rx_len_;
      } else if (rx_len_ >= kMaxReplyData) {
        fail_attempt(TxStatus::Overflow);
        return true;
      }
      return false;
    }
    if (rx_len_ < text_end_ + 2) return false;
    data_len = text_end_;
  }
  if (reply_crc_ok(req, rx_, rx_len_)) {
    finish(TxStatus::Ok, data_len);
  } else {
    fail_attempt(TxStatus::BadCrc);
  }
  return true;
}

void Engine::step() {
  // Bounded: each pass either makes progress or returns.
  for (uint8_t guard = 0; guard < 2 * kQueueDepth + 2; ++guard) {
    switch (state_) {
      case State::Idle:
        if (count_ == 0) return;
        try_ = 1;
        begin_attempt();
        break;
      case State::Settling:
        while (line_.read() >= 0) quiet_since_us_ = clock_.micros();  // not quiet yet
        if (clock_.micros() - quiet_since_us_ < gap_us_) return;
        if (settle_retry_) {
          begin_attempt();
        } else {
          state_ = State::Idle;
        }
        break;
      case State::Sending: {
        const Request& req = queue_[head_].req;
        sent_ = static_cast<uint8_t>(
            sent_ + line_.write(req.bytes + sent_, static_cast<uint8_t>(req.length - sent_)));
        if (sent_ < req.length) return;
        state_ = State::Waiting;
        wait_start_us_ = clock_.micros();
        const uint32_t tx_us = static_cast<uint32_t>(req.length) * cfg_.byte_time_us;
        quiet_since_us_ = wait_start_us_ + tx_us;  // the last byte leaves about then
        wait_us_ = cfg_.reply_timeout_us + tx_us;
        break;
      }
      case State::Waiting: {
        bool restarted = false;
        while (line_.available() > 0) {
          const int16_t c = line_.read();
          if (c < 0) break;
          quiet_since_us_ = clock_.micros();
          if (take_byte(static_cast<uint8_t>(c))) {
            restarted = true;
            break;
          }
        }
        if (restarted) break;
        if (clock_.micros() - wait_start_us_ > wait_us_) {
          fail_attempt(rx_len_ == 0 ? TxStatus::NoReply : TxStatus::ShortReply);
          break;
        }
        return;
      }
    }
  }
}

}  // namespace roboclaw
}  // namespace fw
}  // namespace htetro
