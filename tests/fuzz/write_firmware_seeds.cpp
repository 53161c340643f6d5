// Writes the firmware fuzzer's seed scripts (firmware_seeds.cpp), one file
// each, into argv[1].
#include <cstdio>
#include <string>

#include "firmware_rig.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  for (const htetro_fuzz::Seed& s : htetro_fuzz::firmware_seeds()) {
    const std::string path = std::string(argv[1]) + "/" + s.name;
    FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
    const bool ok = std::fwrite(s.script.data(), 1, s.script.size(), f) == s.script.size();
    if (std::fclose(f) != 0 || !ok) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}
