// The firmware's host ByteStream on the master side of a pseudo-terminal.
// The slave is opened raw (cfmakeraw) and kept open, so a host may close
// and reopen it (reconnection) without the master seeing a hang-up.
#pragma once

#include <cstdint>
#include <deque>
#include <string>

#include "hal/byte_stream.hpp"

namespace htetro::sim {

class PtyStream final : public fw::hal::ByteStream {
 public:
  /// Opens a pty pair; ok() false and error() set on failure.
  PtyStream();
  ~PtyStream();
  bool ok() const { return master_ >= 0; }
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  int master_fd() const { return master_; }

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
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
  std::string error_;
  std::deque<uint8_t> rx_;
  bool connected_ = true;
  uint64_t bytes_in_ = 0, bytes_out_ = 0;
};

}  // namespace htetro::sim
