// The firmware end of the host link (docs/protocol.md): bytes from the host
// ByteStream -> frame decoder -> parse_command -> sequence check -> the
// CommandInterface; replies (HelloReply, Ack, Nack, ParamValue) and one
// Telemetry frame per control tick go back through a transmit ring.
//
// Portable (HAL only, no heap, C++14): the same object runs on the AVR
// (avr/main.cpp, statically allocated) and natively (tests, htetro-fw-sim).
// RAM: the decoder's frame buffer (98 B) + the transmit ring (256 B, 255
// usable) + a few counters; no other buffers live between calls. Frames are
// encoded straight into the ring (link::RingFrameWriter, no staging copy).
// The ring is drained by write() each poll, or, when the stream accepts it
// (ByteStream::attach_tx_ring: the AVR's host UART), by the stream itself.
//
// Rules it enforces on top of the parser (docs/protocol.md, "Handshake" and
// "Sequence numbers"):
//  - nothing but Hello is executed before a Hello with the right protocol
//    version (NACK NoHandshake); a Hello with another version is answered
//    with HelloReply status VersionMismatch and leaves the link closed;
//  - every well-formed command after the handshake must carry a new seq
//    (NACK Duplicate / Stale otherwise, nothing executed);
//  - a frame with a bad CRC, truncated or overlong is counted, never
//    answered and never executed.
// Transmit ring full: the frame is not queued and counted (tx_dropped).
#pragma once

#include <stdint.h>

#include "app/command_interface.hpp"
#include "hal/byte_stream.hpp"
#include "htetro/link/frame_decoder.hpp"
#include "htetro/link/parse.hpp"
#include "htetro/link/sequence.hpp"

#ifndef HTETRO_FW_VERSION_MAJOR
#define HTETRO_FW_VERSION_MAJOR 0
#endif
#ifndef HTETRO_FW_VERSION_MINOR
#define HTETRO_FW_VERSION_MINOR 1
#endif
#ifndef HTETRO_FW_VERSION_PATCH
#define HTETRO_FW_VERSION_PATCH 0
#endif
#ifndef HTETRO_FW_BUILD_ID
#define HTETRO_FW_BUILD_ID 0x00000000u  // e.g. -DHTETRO_FW_BUILD_ID=0x$(git rev-parse --short=8 HEAD)
#endif

namespace htetro {
namespace fw {

class LinkServer {
 public:
  static constexpr uint16_t kTxRing = 256;     ///< transmit ring [bytes]; uint8_t indices wrap at it
  static constexpr uint8_t kTxCapacity = 255;  ///< bytes the ring holds (head == tail: empty)
  /// Received bytes handled per poll() at most (the AVR's receive ring is 64).
  static constexpr uint8_t kMaxRxPerPoll = 96;

  LinkServer(CommandInterface& commands, hal::ByteStream& host);

  /// Every main-loop pass: drain the transmit ring, feed received bytes to
  /// the decoder until one good frame is complete and dispatch it, or, when
  /// no frame completed, queue the Telemetry frame that is due (one every
  /// telemetry_every_ticks() ticks). Never blocks; bounded: one frame's
  /// work (a command or a telemetry frame) a call, plus up to kMaxRxPerPoll
  /// bytes of decoding and the ring's drain.
  void poll();

  /// The main loop's pass: poll() only when it has work, else a few loads
  /// and compares (inline). rx_waiting: the host stream has received bytes;
  /// tick_count: the firmware's tick counter (both read inline by the
  /// caller, who knows the concrete objects). Work is: bytes received, a
  /// tick since the last telemetry check (a frame may be due), or ring bytes
  /// to drain by write() (none when the stream drains the ring itself).
  /// Equivalent to calling poll() every pass.
  void poll_when_needed(bool rx_waiting, uint32_t tick_count) {
    if (rx_waiting || tick_count != checked_tick_ || (!stream_drains_ && ring_.head != ring_.tail)) poll();
  }

  /// Test hook: the protocol version this server speaks and advertises
  /// (default link::kProtocolVersion), to play an older or newer firmware.
  void set_protocol_version(uint16_t v) { protocol_ = v; }

  bool handshake() const { return handshake_; }
  const link::FrameCounters& counters() const { return decoder_.counters(); }
  uint16_t rejected() const { return rejected_; }      ///< commands NACKed (wraps)
  uint16_t accepted() const { return accepted_; }      ///< commands ACKed / answered (wraps)
  uint16_t tx_dropped() const { return tx_dropped_; }  ///< frames not queued: ring full (wraps)
  /// Bytes queued and not yet taken by the stream.
  uint8_t tx_pending() const { return static_cast<uint8_t>(ring_.head - ring_.tail); }
  uint16_t last_seq() const { return last_accepted_seq_; }

 private:
  void handle_frame(const uint8_t* p, size_t n);
  link::ParseResult execute(const link::Command& c, link::ParseResult r);
  link::ParseResult refuse(const link::ParseResult& r, link::Error res) const;
  void send_telemetry();
  template <typename M>
  bool queue(const M& m);
  bool reserve(size_t payload_size);
  void publish(uint8_t head);
  void drain();

  CommandInterface& commands_;
  hal::ByteStream& host_;
  link::FrameDecoder decoder_;
  link::SeqTracker seq_;
  hal::TxRing ring_;                     ///< head: next byte written; tail: next byte sent
  bool stream_drains_ = false;           ///< host_ took the ring (attach_tx_ring): no write() drain
  uint32_t checked_tick_ = 0xFFFFFFFFu;  ///< tick_count() of the last telemetry check
  uint16_t protocol_ = link::kProtocolVersion;
  bool handshake_ = false;
  bool sent_any_telemetry_ = false;
  uint32_t last_tick_ = 0;
  uint16_t rejected_ = 0;
  uint16_t accepted_ = 0;
  uint16_t tx_dropped_ = 0;
  uint16_t last_accepted_seq_ = 0;
};

}  // namespace fw
}  // namespace htetro
