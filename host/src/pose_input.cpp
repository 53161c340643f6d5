#include "htetro_host/pose_input.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>

namespace htetro::host {

bool parse_pose_line(const std::string& line, PoseMeasurement* out) {
  std::istringstream in(line);
  double t, x, y, th;
  if (!(in >> t >> x >> y >> th)) return false;
  std::string extra;
  if (in >> extra) return false;
  if (!std::isfinite(t) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(th)) return false;
  out->stamp = t;
  out->pose = {x, y, th};
  return true;
}

UdpPoseInput::UdpPoseInput(int port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error_ = std::string("cannot create a UDP socket: ") + std::strerror(errno);
    return;
  }
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    error_ = "cannot listen on UDP 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
  }
}

UdpPoseInput::~UdpPoseInput() {
  if (fd_ >= 0) ::close(fd_);
}

std::optional<PoseMeasurement> UdpPoseInput::take(double now) {
  std::optional<PoseMeasurement> newest;
  char buf[2048];
  for (;;) {
    const ssize_t n = ::recv(fd_, buf, sizeof buf - 1, 0);
    if (n <= 0) break;
    buf[n] = '\0';
    std::istringstream lines(buf);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      PoseMeasurement m;
      if (!parse_pose_line(line, &m)) {
        ++bad_lines_;
        continue;
      }
      const double d = now - m.stamp;
      if (!have_offset_ || d < offset_) offset_ = d;
      have_offset_ = true;
      m.stamp += offset_;
      if (!newest || m.stamp >= newest->stamp) newest = m;
    }
  }
  return newest;
}

}  // namespace htetro::host
