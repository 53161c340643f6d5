#include "pty_stream.hpp"

#include <vector>

namespace htetro::sim {

uint8_t PtyStream::write(const uint8_t* data, uint8_t n) {
  if (!connected_) return n;  // bytes vanish on a cut link
  const size_t k = pty_.write(data, n);
  bytes_out_ += k;
  return static_cast<uint8_t>(k);
}

uint8_t PtyStream::available() const {
  return static_cast<uint8_t>(rx_.size() > 255 ? 255 : rx_.size());
}

int16_t PtyStream::read() {
  if (rx_.empty()) return -1;
  const uint8_t b = rx_.front();
  rx_.pop_front();
  return b;
}

void PtyStream::pump() {
  std::vector<uint8_t> in;
  pty_.read_available(&in);
  if (!connected_) return;  // what the host wrote is lost on a cut link
  bytes_in_ += in.size();
  rx_.insert(rx_.end(), in.begin(), in.end());
}

}  // namespace htetro::sim
