// The firmware's host ByteStream on a simulator's pseudo-terminal
// (htetro_sim/pty.hpp), with fault injection (a cut link).
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "hal/byte_stream.hpp"
#include "htetro_sim/pty.hpp"

namespace htetro::sim {

class PtyStream final : public fw::hal::ByteStream {
 public:
  /// Opens a pty pair; ok() false and error() set on failure.
  PtyStream() = default;
  bool ok() const { return pty_.ok(); }
  const std::string& error() const { return pty_.error(); }
  const std::string& path() const { return pty_.path(); }
  int master_fd() const { return pty_.master_fd(); }

  uint8_t write(const uint8_t* data, uint8_t n) override;
  uint8_t tx_free() const override { return connected_ ? 255 : 0; }
  uint8_t available() const override;
  int16_t read() override;

  /// Moves bytes between the pty and the ring (non-blocking).
  void pump();
  /// Fault injection: a cut link drops everything in both directions.
  void cut(bool c) { connected_ = !c; }
  uint64_t bytes_in() const { return bytes_in_; }
  uint64_t bytes_out() const { return bytes_out_; }

 private:
  Pty pty_;
  std::deque<uint8_t> rx_;
  bool connected_ = true;
  uint64_t bytes_in_ = 0, bytes_out_ = 0;
};

}  // namespace htetro::sim
