#include "htetro_host/pose_input.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace htetro::host {

namespace {

/// Strict: a whole token as a decimal number (inf/nan spelled out parse, so
/// the caller can tell them apart from garbage).
bool token_number(const char** p, double* out) {
  while (**p == ' ' || **p == '\t') ++*p;
  if (**p == '\0') return false;
  char* end = nullptr;
  const double v = std::strtod(*p, &end);
  if (end == *p) return false;
  if (*end != '\0' && *end != ' ' && *end != '\t') return false;
  *out = v;
  *p = end;
  return true;
}

bool same_endpoint(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_addr.s_addr == b.sin_addr.s_addr && a.sin_port == b.sin_port;
}

std::string endpoint_text(const sockaddr_in& a) {
  char ip[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
}

}  // namespace

std::string rejection_text(const PoseRejections& r) {
  return "malformed " + std::to_string(r.malformed) + ", non-finite " + std::to_string(r.non_finite) +
         ", other sender " + std::to_string(r.other_sender) + ", non-monotonic " +
         std::to_string(r.non_monotonic) + ", far-future " + std::to_string(r.far_future) + ", jump " +
         std::to_string(r.jump);
}

PoseLine parse_pose_line(const std::string& line, PoseMeasurement* out) {
  std::string text = line;
  while (!text.empty() && (text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) text.pop_back();
  const char* p = text.c_str();
  double v[4];
  for (double& x : v) {
    if (!token_number(&p, &x)) return PoseLine::Malformed;
  }
  if (*p != '\0') return PoseLine::Malformed;
  for (double x : v) {
    if (!std::isfinite(x)) return PoseLine::NonFinite;
  }
  out->stamp = v[0];
  out->pose = {v[1], v[2], v[3]};
  return PoseLine::Ok;
}

bool parse_ipv4_endpoint(const std::string& text, sockaddr_in* out) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return false;
  const std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  for (char c : port) {
    if (c < '0' || c > '9') return false;
  }
  if (port.size() > 5) return false;
  const long n = std::strtol(port.c_str(), nullptr, 10);
  if (n < 1 || n > 65535) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(n));
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return false;
  *out = a;
  return true;
}

bool pose_jump_ok(const Pose2& predicted, const Pose2& measured, double max_m, double max_rad) {
  const double d = std::hypot(measured.x - predicted.x, measured.y - predicted.y);
  const double a = std::fabs(std::remainder(measured.theta - predicted.theta, 2.0 * M_PI));
  return d <= max_m && a <= max_rad;
}

UdpPoseInput::UdpPoseInput(const UdpPoseConfig& config) : config_(config) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(config.port));
  if (::inet_pton(AF_INET, config.bind_address.c_str(), &a.sin_addr) != 1) {
    error_ = "--pose-bind '" + config.bind_address + "' is not an IPv4 address";
    return;
  }
  if (!config.sender.empty()) {
    if (!parse_ipv4_endpoint(config.sender, &sender_)) {
      error_ = "--pose-sender '" + config.sender + "' is not ADDR:PORT";
      return;
    }
    have_sender_ = true;
  }
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error_ = std::string("cannot create a UDP socket: ") + std::strerror(errno);
    return;
  }
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    error_ = "cannot listen on UDP " + config.bind_address + ":" + std::to_string(config.port) + ": " +
             std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
  }
}

UdpPoseInput::~UdpPoseInput() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpPoseInput::bound_port() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return -1;
  return ntohs(a.sin_port);
}

std::string UdpPoseInput::bound_address() const {
  sockaddr_in a{};
  socklen_t n = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &n) != 0) return "";
  char ip[INET_ADDRSTRLEN] = "";
  ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return ip;
}

bool UdpPoseInput::sender_allowed(const sockaddr_in& from) {
  if (have_sender_ && same_endpoint(from, sender_)) return true;
  ++rejections_.other_sender;
  for (const sockaddr_in& w : warned_) {
    if (same_endpoint(w, from)) return false;
  }
  if (warned_.size() < 64) {
    warned_.push_back(from);
    if (config_.warnings != nullptr) {
      *config_.warnings << "pose input: ignoring poses from " << endpoint_text(from) << " (accepting only "
                        << endpoint_text(sender_) << ")\n"
                        << std::flush;
    }
  }
  return false;
}

void UdpPoseInput::take_line(const std::string& line, double now, std::optional<PoseMeasurement>* newest) {
  PoseMeasurement m;
  switch (parse_pose_line(line, &m)) {
    case PoseLine::Malformed:
      ++rejections_.malformed;
      return;
    case PoseLine::NonFinite:
      ++rejections_.non_finite;
      return;
    case PoseLine::Ok:
      break;
  }
  if (have_stamp_ && !(m.stamp > last_stamp_)) {
    ++rejections_.non_monotonic;
    return;
  }
  const double d = now - m.stamp;  // host minus sender clock, plus the delay
  if (have_offset_ && m.stamp + offset_ > now + config_.max_future_s) {
    ++rejections_.far_future;
    return;
  }
  if (!have_offset_ || d < offset_) offset_ = d;
  have_offset_ = true;
  have_stamp_ = true;
  last_stamp_ = m.stamp;
  m.stamp += offset_;
  ++accepted_;
  *newest = m;
}

std::optional<PoseMeasurement> UdpPoseInput::take(double now) {
  std::optional<PoseMeasurement> newest;
  char buf[2048];
  for (;;) {
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf, sizeof buf - 1, 0, reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) break;
    buf[n] = '\0';
    // The first sender of a well-formed line becomes the accepted one.
    const bool first = !have_sender_;
    if (!first && !sender_allowed(from)) continue;
    const long accepted_before = accepted_;
    const char* p = buf;
    while (*p != '\0') {
      const char* e = std::strchr(p, '\n');
      const std::string line = e ? std::string(p, e) : std::string(p);
      p = e ? e + 1 : p + line.size();
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      take_line(line, now, &newest);
    }
    if (first && accepted_ > accepted_before) {
      have_sender_ = true;
      sender_ = from;
    }
  }
  return newest;
}

}  // namespace htetro::host
