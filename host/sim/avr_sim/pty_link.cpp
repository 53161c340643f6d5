#include "pty_link.hpp"

#include <fcntl.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace htetro::avrsim {

PtyLink::~PtyLink() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
}

bool PtyLink::open(std::string* error) {
  struct termios tio;
  std::memset(&tio, 0, sizeof tio);
  cfmakeraw(&tio);
  cfsetispeed(&tio, B115200);
  cfsetospeed(&tio, B115200);
  char name[256] = {0};
  if (openpty(&master_, &slave_, name, &tio, nullptr) != 0) {
    *error = std::string("openpty: ") + std::strerror(errno);
    return false;
  }
  const int fl = fcntl(master_, F_GETFL);
  fcntl(master_, F_SETFL, fl | O_NONBLOCK);
  path_ = name;
  return true;
}

void PtyLink::read_available(std::vector<uint8_t>* out) {
  uint8_t buf[512];
  for (;;) {
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) return;
    out->insert(out->end(), buf, buf + n);
  }
}

void PtyLink::write(const std::vector<uint8_t>& bytes) {
  size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(master_, bytes.data() + off, bytes.size() - off);
    if (n <= 0) return;  // host not reading: drop, as a USB bridge would
    off += static_cast<size_t>(n);
  }
}

}  // namespace htetro::avrsim
