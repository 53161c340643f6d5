#include "htetro_sim/truth_publisher.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace htetro::sim {

TruthPublisher::TruthPublisher(int port) : port_(port) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) error_ = std::string("cannot open a UDP socket: ") + std::strerror(errno);
}

TruthPublisher::~TruthPublisher() {
  if (fd_ >= 0) ::close(fd_);
}

void TruthPublisher::update(double t, const host::Pose2& pose) {
  if (fd_ < 0 || (next_ >= 0.0 && t + 1e-9 < next_)) return;
  next_ = (next_ < 0.0 ? t : next_) + kPeriod;
  if (next_ <= t) next_ = t + kPeriod;  // after a gap: one pose now, not a burst
  char line[96];
  const int n = std::snprintf(line, sizeof line, "%.4f %.6f %.6f %.6f\n", t, pose.x, pose.y, pose.theta);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port_));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::sendto(fd_, line, static_cast<size_t>(n), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) == n)
    ++sent_;
}

}  // namespace htetro::sim
