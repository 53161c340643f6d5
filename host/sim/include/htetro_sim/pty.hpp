// A pseudo-terminal pair for a simulator's host link: the master side is the
// simulated device's end (non-blocking), the slave's path is what a host
// opens as its serial port. The slave is opened raw (cfmakeraw, 115200 baud)
// and kept open, so a host may close and reopen it (reconnection) without the
// master seeing a hang-up. Used by htetro-fw-sim (through PtyStream) and
// htetro-avr-sim.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace htetro::sim {

class Pty {
 public:
  /// Opens the pair; ok() false and error() set on failure.
  Pty();
  ~Pty();
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  bool ok() const { return master_ >= 0; }
  const std::string& error() const { return error_; }
  /// The slave's device path (e.g. /dev/pts/7).
  const std::string& path() const { return path_; }
  int master_fd() const { return master_; }

  /// Non-blocking: appends what the host wrote; the number of bytes appended.
  size_t read_available(std::vector<uint8_t>* out);
  /// Non-blocking best effort: the bytes the kernel took (it buffers ~4 KB;
  /// a host not reading loses the rest, as with a USB serial bridge).
  size_t write(const uint8_t* data, size_t n);

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
  std::string error_;
};

}  // namespace htetro::sim
