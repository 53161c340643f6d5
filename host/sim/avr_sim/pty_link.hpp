// The host UART0 bridged to a pseudo-terminal the harness owns (openpty, raw).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace htetro::avrsim {

class PtyLink {
 public:
  PtyLink() = default;
  ~PtyLink();
  PtyLink(const PtyLink&) = delete;
  PtyLink& operator=(const PtyLink&) = delete;

  bool open(std::string* error);
  const std::string& path() const { return path_; }
  /// Non-blocking: appends what the host wrote.
  void read_available(std::vector<uint8_t>* out);
  /// Non-blocking best effort (the kernel buffers ~4 KB).
  void write(const std::vector<uint8_t>& bytes);

 private:
  int master_ = -1;
  int slave_ = -1;  ///< kept open so the master never sees a hang-up between hosts
  std::string path_;
};

}  // namespace htetro::avrsim
