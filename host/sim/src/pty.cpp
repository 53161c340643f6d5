#include "htetro_sim/pty.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace htetro::sim {

Pty::Pty() {
  char name[256] = {};
  termios t{};
  cfmakeraw(&t);
  cfsetispeed(&t, B115200);
  cfsetospeed(&t, B115200);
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

Pty::~Pty() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
}

size_t Pty::read_available(std::vector<uint8_t>* out) {
  size_t total = 0;
  uint8_t buf[512];
  for (;;) {
    const ssize_t k = ::read(master_, buf, sizeof buf);
    if (k <= 0) return total;
    out->insert(out->end(), buf, buf + k);
    total += static_cast<size_t>(k);
  }
}

size_t Pty::write(const uint8_t* data, size_t n) {
  size_t off = 0;
  while (off < n) {
    const ssize_t k = ::write(master_, data + off, n - off);
    if (k <= 0) break;
    off += static_cast<size_t>(k);
  }
  return off;
}

}  // namespace htetro::sim
