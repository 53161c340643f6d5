#include "pty_stream.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace htetro::sim {

PtyStream::PtyStream() {
  char name[256] = {};
  termios t{};
  cfmakeraw(&t);
  if (::openpty(&master_, &slave_, name, &t, nullptr) != 0) {
    error_ = std::string("openpty failed: ") + std::strerror(errno);
    master_ = slave_ = -1;
    return;
  }
  path_ = name;
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  ::fcntl(master_, F_SETFD, FD_CLOEXEC);
  ::fcntl(slave_, F_SETFD, FD_CLOEXEC);
}

PtyStream::~PtyStream() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
}

uint8_t PtyStream::write(const uint8_t* data, uint8_t n) {
  if (!connected_) return n;  // bytes vanish on a cut link
  const ssize_t k = ::write(master_, data, n);
  if (k <= 0) return 0;
  bytes_out_ += static_cast<uint64_t>(k);
  return static_cast<uint8_t>(k);
}

uint8_t PtyStream::available() const { return static_cast<uint8_t>(rx_.size() > 255 ? 255 : rx_.size()); }

int16_t PtyStream::read() {
  if (rx_.empty()) return -1;
  const uint8_t b = rx_.front();
  rx_.pop_front();
  return b;
}

void PtyStream::pump() {
  uint8_t buf[512];
  for (;;) {
    const ssize_t k = ::read(master_, buf, sizeof buf);
    if (k <= 0) break;
    if (!connected_) continue;
    bytes_in_ += static_cast<uint64_t>(k);
    rx_.insert(rx_.end(), buf, buf + k);
  }
}

}  // namespace htetro::sim
