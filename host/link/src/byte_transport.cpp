#include "htetro_host/byte_transport.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace htetro::host {

FdTransport::~FdTransport() {
  close_fd();
}

void FdTransport::close_fd() {
  if (own_ && fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool FdTransport::write(const uint8_t* data, size_t n) {
  size_t done = 0;
  int spins = 0;
  while (done < n) {
    if (fd_ < 0) return false;
    const ssize_t k = ::write(fd_, data + done, n - done);
    if (k > 0) {
      done += static_cast<size_t>(k);
      continue;
    }
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
      if (++spins > 200) return false;  // 2 s without progress
      continue;
    }
    return false;
  }
  return true;
}

long FdTransport::read(uint8_t* out, size_t cap, double timeout_s) {
  if (fd_ < 0) return -1;
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(timeout_s * 1000.0 + 0.5);
  const int r = ::poll(&p, 1, ms);
  if (r < 0) return errno == EINTR ? 0 : -1;
  if (r == 0) return 0;
  if (p.revents & POLLIN) {
    const ssize_t k = ::read(fd_, out, cap);
    if (k > 0) return static_cast<long>(k);
    if (k == 0) return -1;
    return (errno == EAGAIN || errno == EINTR) ? 0 : -1;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return -1;
  return 0;
}

namespace {
bool baud_constant(unsigned baud, speed_t* s) {
  switch (baud) {
    case 9600:
      *s = B9600;
      return true;
    case 19200:
      *s = B19200;
      return true;
    case 38400:
      *s = B38400;
      return true;
    case 57600:
      *s = B57600;
      return true;
    case 115200:
      *s = B115200;
      return true;
    case 230400:
      *s = B230400;
      return true;
    case 460800:
      *s = B460800;
      return true;
    case 500000:
      *s = B500000;
      return true;
    case 1000000:
      *s = B1000000;
      return true;
    default:
      return false;
  }
}
}  // namespace

int SerialPort::open_fd(const std::string& path, unsigned baud, std::string* error) {
  speed_t speed;
  if (!baud_constant(baud, &speed)) {
    if (error) *error = "unsupported baud rate " + std::to_string(baud);
    return -1;
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    if (error) {
      *error = "cannot open " + path + ": " + std::strerror(e);
      if (e == EBUSY) *error = path + " is busy (used by another program)";
      if (e == EACCES) *error += " (add yourself to the dialout group)";
    }
    return -1;
  }
  termios t{};
  if (!::isatty(fd) || ::tcgetattr(fd, &t) != 0) {
    if (error) *error = path + " is not a serial port";
    ::close(fd);
    return -1;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || ::ioctl(fd, TIOCEXCL) != 0) {
    if (error) *error = path + " is busy (used by another program)";
    ::close(fd);
    return -1;
  }
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  if (::tcsetattr(fd, TCSANOW, &t) != 0) {
    if (error) *error = "cannot configure " + path + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  ::tcflush(fd, TCIOFLUSH);
  return fd;
}

std::unique_ptr<SerialPort> SerialPort::open(const std::string& path, unsigned baud, std::string* error) {
  const int fd = open_fd(path, baud, error);
  if (fd < 0) return nullptr;
  return std::unique_ptr<SerialPort>(new SerialPort(fd, path, baud));
}

bool SerialPort::baud_supported(unsigned baud) {
  speed_t s;
  return baud_constant(baud, &s);
}

void SerialPort::release() {
  if (fd_ >= 0) ::ioctl(fd_, TIOCNXCL);
  close_fd();
}

SerialPort::~SerialPort() {
  release();
}

bool SerialPort::reopen(std::string* error) {
  release();
  fd_ = open_fd(path_, baud_, error);
  return fd_ >= 0;
}

bool BytePipeEnd::write(const uint8_t* data, size_t n) {
  std::lock_guard<std::mutex> l(out_->m);
  if (out_->closed) return false;
  out_->bytes.insert(out_->bytes.end(), data, data + n);
  out_->cv.notify_all();
  return true;
}

long BytePipeEnd::read(uint8_t* out, size_t cap, double timeout_s) {
  std::unique_lock<std::mutex> l(in_->m);
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s > 0 ? timeout_s : 0);
  in_->cv.wait_until(l, until, [&] { return !in_->bytes.empty() || in_->closed; });
  if (in_->bytes.empty()) return in_->closed ? -1 : 0;
  size_t k = 0;
  while (k < cap && !in_->bytes.empty()) {
    out[k++] = in_->bytes.front();
    in_->bytes.pop_front();
  }
  return static_cast<long>(k);
}

bool BytePipeEnd::pop(uint8_t* b) {
  std::lock_guard<std::mutex> l(in_->m);
  if (in_->bytes.empty()) return false;
  *b = in_->bytes.front();
  in_->bytes.pop_front();
  return true;
}

void BytePipeEnd::close() {
  for (const auto& c : {in_, out_}) {
    std::lock_guard<std::mutex> l(c->m);
    c->closed = true;
    c->cv.notify_all();
  }
}

std::pair<std::unique_ptr<BytePipeEnd>, std::unique_ptr<BytePipeEnd>> make_byte_pipe() {
  auto a = std::make_shared<BytePipeEnd::Channel>();
  auto b = std::make_shared<BytePipeEnd::Channel>();
  return {std::make_unique<BytePipeEnd>(a, b), std::make_unique<BytePipeEnd>(b, a)};
}

}  // namespace htetro::host
