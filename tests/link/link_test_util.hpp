// Test helpers for the link suites: frame a payload, feed bytes to a decoder
// and collect what comes out.
#pragma once

#include <cstdint>
#include <vector>

#include "htetro/link/link.hpp"

namespace link_test {

using Bytes = std::vector<uint8_t>;

inline Bytes frame_of(const Bytes& payload) {
  Bytes out(htetro::link::max_wire_size(payload.size()));
  const size_t n = htetro::link::encode_frame(payload.data(), payload.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

template <typename M>
Bytes payload_of(const M& m) {
  Bytes out(htetro::link::kMaxPayload);
  out.resize(encode(m, out.data(), out.size()));
  return out;
}

struct Fed {
  std::vector<Bytes> frames;                      ///< payloads of good frames, in order
  std::vector<htetro::link::FrameStatus> events;  ///< every non-Pending status
};

inline void feed(htetro::link::FrameDecoder* d, const Bytes& bytes, Fed* fed) {
  for (uint8_t b : bytes) {
    const htetro::link::FrameStatus s = d->feed(b);
    if (s == htetro::link::FrameStatus::Pending) continue;
    fed->events.push_back(s);
    if (s == htetro::link::FrameStatus::Frame) {
      fed->frames.emplace_back(d->payload(), d->payload() + d->payload_size());
    }
  }
}

inline Fed feed_all(htetro::link::FrameDecoder* d, const Bytes& bytes) {
  Fed fed;
  feed(d, bytes, &fed);
  return fed;
}

inline Bytes concat(const Bytes& a, const Bytes& b) {
  Bytes out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

}  // namespace link_test
