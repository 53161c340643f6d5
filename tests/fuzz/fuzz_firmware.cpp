// libFuzzer target: the firmware's command handling (LinkServer + Firmware on
// the native test doubles), one script per input (firmware_rig.hpp says the
// format and the invariants). A broken invariant is printed and abort()ed so
// that the fuzzer keeps the input as a crash artifact.
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "firmware_rig.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const htetro_fuzz::RigResult r = htetro_fuzz::run_firmware_input(data, size);
  if (!r.violation.empty()) {
    fprintf(stderr, "firmware invariant broken: %s\n", r.violation.c_str());
    abort();
  }
  return 0;
}
