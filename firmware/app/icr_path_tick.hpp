// The ICR-path mode's part of CoreController (transient_mode = icr-path):
// FixedIcrPath (htetro/fixed/fixed_icr_path.hpp), its last command, and the
// conversions of that command to CoreOutput.
//
// A build capability: HTETRO_FW_ICR_PATH (htetro_fw_app's public compile
// definition; CMake option of the same name for the AVR image,
// docs/firmware.md). With 1 (the native library: SITL, tests, `htetro sim`)
// IcrPathTick is the tick. With 0 (the AVR image's default: the port's tick
// does not fit the 20 ms period and its code not the flash target) it is an
// empty class whose kBuilt is false: CoreController then holds no
// FixedIcrPath, compiles no ICR tick, runs the paper's tick whatever
// transient_mode says, and the firmware refuses transient_mode = icr-path
// (Firmware::param_allowed).
//
// Every TU that includes this header must see the same value (the class
// layouts differ), hence the #error when it is missing.
#pragma once

#include <stdint.h>

#include "app/supervisor.hpp"
#include "htetro/fixed/fixed_controller.hpp"
#include "htetro/params.hpp"
#include "htetro/twist.hpp"

#if !defined(HTETRO_FW_ICR_PATH)
#error "HTETRO_FW_ICR_PATH must be 0 or 1 (htetro_fw_app's compile definition, firmware/CMakeLists.txt)"
#elif HTETRO_FW_ICR_PATH
#include "htetro/fixed/fixed_icr_path.hpp"

namespace htetro {
namespace fw {

struct CoreOutput;

class IcrPathTick {
 public:
  static constexpr bool kBuilt = true;
  /// New parameters; g: the paper's tick's geometry. Resets the transient.
  void set_params(const RobotParams<float>& p, const fixed::FixedGeometry& g) {
    icr_.set_params(fixed::fixed_icr_params(p));
    set_geometry(g);
  }
  /// The ICR path's geometry from the paper's tick's (set-up time). Resets the transient.
  void set_geometry(const fixed::FixedGeometry& g) {
    icr_.set_geometry(fixed::fixed_icr_geometry(g, icr_.params().L));
  }
  void reset() { icr_.reset(); }
  /// The tick (its counters, for tests and studies).
  const fixed::FixedIcrPath& path() const { return icr_; }
  /// CoreController::step in the ICR-path mode (same contract). Out of
  /// line: its frame (FixedIcrPath::step's plan and emits) would otherwise
  /// widen the paper's tick's.
  __attribute__((noinline)) void step(const BodyTwist<float>& cmd, const fixed::Angle beta[kModuleCount],
                                      uint32_t dt_us, CoreOutput* out, const WheelRates* applied,
                                      int32_t step_mrad);
  /// CoreController::measure_residual_e4 after this tick: the headings it
  /// commands for the end of the tick, over the set it drives; g: the
  /// paper's tick's geometry.
  int16_t measure_residual_e4(const fixed::FixedGeometry& g) const;

 private:
  fixed::FixedIcrPath icr_;
  fixed::FixedIcrCommand last_ = fixed::FixedIcrCommand();
};

}  // namespace fw
}  // namespace htetro
#else
namespace htetro {
namespace fw {

struct CoreOutput;

/// Built without the ICR-path mode: nothing held, nothing run (CoreController
/// never calls step: kBuilt is false).
class IcrPathTick {
 public:
  static constexpr bool kBuilt = false;
  void set_params(const RobotParams<float>&, const fixed::FixedGeometry&) {}
  void set_geometry(const fixed::FixedGeometry&) {}
  void reset() {}
  void step(const BodyTwist<float>&, const fixed::Angle*, uint32_t, CoreOutput*, const WheelRates*, int32_t) {
  }
  int16_t measure_residual_e4(const fixed::FixedGeometry&) const { return 0; }
};

}  // namespace fw
}  // namespace htetro
#endif
