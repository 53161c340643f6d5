// Writes the fuzzer's seed corpus: one valid framed message of every type,
// a few malformed ones, and a noisy stream, one file each, into argv[1].
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "htetro/link/link.hpp"

namespace hl = htetro::link;
using Bytes = std::vector<uint8_t>;

namespace {
template <typename M>
Bytes framed(const M& m) {
  Bytes out(hl::kMaxWireFrame);
  out.resize(hl::encode_message_frame(m, out.data(), out.size()));
  return out;
}
Bytes raw_framed(Bytes payload) {
  Bytes out(hl::max_wire_size(payload.size()));
  out.resize(hl::encode_frame(payload.data(), payload.size(), out.data(), out.size()));
  return out;
}
bool write(const std::string& dir, const std::string& name, const Bytes& b) {
  FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(b.data(), 1, b.size(), f) == b.size();
  return std::fclose(f) == 0 && ok;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  hl::Telemetry t{};
  t.mode = hl::RunMode::Twist;
  t.shape = htetro::Shape::S;
  for (int w = 0; w < 8; ++w) {
    t.encoder[w] = 1000 * w - 3000;
    t.wheel_mrad[w] = static_cast<int16_t>(500 * w);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<std::pair<std::string, Bytes>> seeds = {
      {"hello", framed(hl::HelloCmd{1, hl::kProtocolVersion})},
      {"twist", framed(hl::TwistCmd{2, 0.2f, -0.1f, 0.3f})},
      {"icr_twist", framed(hl::IcrTwistCmd{3, 0.7f, 0.2f, 0.1f})},
      {"stop", framed(hl::StopCmd{4})},
      {"release_lock", framed(hl::ReleaseLockCmd{5})},
      {"confirm_shape", framed(hl::ConfirmShapeCmd{6, htetro::Shape::L})},
      {"set_shape", framed(hl::SetShapeCmd{7, htetro::Shape::Z})},
      {"drive_module", framed(hl::DriveModuleCmd{8, 1, 2.0f, -2.0f})},
      {"drive_all", framed(hl::DriveAllCmd{9, {1, -1, 2, -2, 3, -3, 4, -4}})},
      {"clear_faults", framed(hl::ClearFaultsCmd{10, hl::fault::kAll})},
      {"get_param", framed(hl::GetParamCmd{11, 8})},
      {"set_param", framed(hl::SetParamCmd{12, 8, 5.0f})},
      {"hello_reply", framed(hl::HelloReply{1, hl::kProtocolVersion, 0, 1, 0, 0x12345678, hl::Error::Ok})},
      {"ack", framed(hl::Ack{2, 0x04})},
      {"nack", framed(hl::Nack{3, 0x02, hl::Error::NotFinite, 7})},
      {"param_value", framed(hl::ParamValue{4, 8, 5.0f})},
      {"telemetry", framed(t)},
      {"twist_nan", framed(hl::TwistCmd{13, nan, 0.0f, 0.0f})},
      {"unknown_type", raw_framed({0x7F, 0x01, 0x00})},
      {"short", raw_framed({0x02})},
      {"noise_then_stop", [] {
         Bytes b{0x13, 0x37, 0xFF, 0x00, 0x00};
         const Bytes s = framed(hl::StopCmd{99});
         b.insert(b.end(), s.begin(), s.end());
         return b;
       }()},
  };
  for (const auto& s : seeds) {
    if (s.second.empty() || !write(dir, s.first, s.second)) {
      std::fprintf(stderr, "fuzz_seeds: cannot write %s\n", s.first.c_str());
      return 1;
    }
  }
  std::printf("fuzz_seeds: %zu seeds in %s\n", seeds.size(), dir.c_str());
  return 0;
}
