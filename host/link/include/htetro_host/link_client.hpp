// The host end of the link protocol (docs/protocol.md) over any
// ByteTransport: version handshake, commands with sequence numbers that wait
// for their Ack/Nack (with a timeout and retries), fire-and-forget twists,
// and the telemetry stream. Single-threaded: every call reads the transport.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "htetro/link/link.hpp"
#include "htetro_host/byte_transport.hpp"
#include "htetro_host/link_status.hpp"

namespace htetro::host {

struct LinkClientConfig {
  double reply_timeout = 0.25;  ///< wait for an Ack/Nack/reply [s]
  int attempts = 3;             ///< sends of a command before giving up (new seq each time)
  /// No telemetry for this long = link lost [s]. Twice the firmware's command
  /// watchdog: the robot's safety is the firmware's (it stops by 250 ms); the
  /// host only has to notice, and a 2-core host stalls for 300 ms at times.
  double telemetry_timeout = 0.5;
};

struct FirmwareInfo {
  uint16_t protocol_version = 0;
  uint8_t major = 0, minor = 0, patch = 0;
  uint32_t build_id = 0;
};

/// Traffic counters, both directions, wire bytes (delimiters included).
struct LinkStats {
  uint64_t bytes_tx = 0, bytes_rx = 0;
  uint64_t frames_tx = 0, frames_rx = 0;
  uint64_t telemetry_frames = 0;
  uint64_t telemetry_bytes = 0;  ///< wire bytes of telemetry frames
  uint64_t twist_frames = 0, twist_bytes = 0;
  uint64_t acks = 0, nacks = 0;
  uint64_t bad_rx = 0;  ///< frames from the firmware that failed CRC/parse
};

class LinkClient {
 public:
  using Clock = std::chrono::steady_clock;

  explicit LinkClient(ByteTransport& transport, LinkClientConfig config = {});

  /// Hello with kProtocolVersion; on VersionMismatch *error says both versions.
  LinkStatus handshake(std::string* error);
  const FirmwareInfo& firmware() const { return info_; }

  // Commands that wait for their Ack (or ParamValue). On Rejected, nack() is the reason.
  LinkStatus stop();
  LinkStatus release_lock();
  LinkStatus confirm_shape(htetro::Shape s);
  LinkStatus set_shape(htetro::Shape s);
  LinkStatus clear_faults(uint16_t mask = link::fault::kAll);
  LinkStatus drive_module(uint8_t module, float left, float right);
  /// One hinge move (hinge 0..2 to 0/90/180 deg); resent while it runs, the keep-alive.
  LinkStatus move_hinge(uint8_t hinge, int16_t to_deg);
  LinkStatus get_param(uint8_t id, float* value);
  LinkStatus set_param(uint8_t id, float value, float* now_in_effect = nullptr);
  /// Fire and forget (the Ack is counted when it arrives; a Nack is kept in nack()).
  LinkStatus send_twist(float vx, float vy, float omega);

  /// Reads whatever arrived, waiting up to timeout_s for the first byte.
  /// Returns Closed when the transport failed.
  LinkStatus poll(double timeout_s);
  /// Telemetry frames received since the last call, oldest first.
  std::vector<link::Telemetry> take_telemetry();
  /// Seconds since the last telemetry frame (since construction if none).
  double since_telemetry() const;
  bool telemetry_lost() const { return since_telemetry() > config_.telemetry_timeout; }

  const link::Nack& nack() const { return nack_; }
  const LinkStats& stats() const { return stats_; }
  ByteTransport& transport() { return transport_; }
  /// One-line description of the last Nack ("Twist refused: WrongState (detail 4)").
  std::string nack_text() const;

 private:
  template <typename M>
  bool send(const M& m, uint64_t* bytes = nullptr);
  template <typename M>
  LinkStatus command(M m, float* param_out = nullptr);
  void handle(const link::Reply& r);
  uint16_t next_seq() { return ++seq_; }

  ByteTransport& transport_;
  LinkClientConfig config_;
  link::FrameDecoder decoder_;
  uint64_t frame_bytes_ = 0;
  uint16_t seq_ = 0;
  FirmwareInfo info_;
  link::Nack nack_{};
  LinkStats stats_;
  std::deque<link::Telemetry> telemetry_;
  Clock::time_point last_telemetry_;
  // Reply matching for the command in flight.
  uint16_t waiting_seq_ = 0;
  bool waiting_ = false;
  bool got_reply_ = false;
  bool got_nack_ = false;
  float param_value_ = 0.0f;
  link::HelloReply hello_{};
  bool got_hello_ = false;
};

// Names of error codes and run modes: link::error_name, link::mode_name.
/// Names of the fault bits set in mask, comma-separated ("watchdog,encoder"), "-" for none; a
/// reserved bit as "bit4".
std::string fault_names(uint16_t mask);

}  // namespace htetro::host
