#include "htetro_sim/steering_calibration.hpp"

#include <cmath>

#include "htetro/scalar_math.hpp"

namespace htetro::sim {

SteeringCalibration calibrate_steering_offsets(fw::Firmware& fw, const std::function<void()>& wait_tick,
                                               const std::array<double, 4>& known_beta, int samples,
                                               int counts_per_turn) {
  SteeringCalibration out;
  const double to_rad = 2.0 * M_PI / static_cast<double>(counts_per_turn);
  std::array<double, 4> sum_c{}, sum_s{};
  for (int n = 0; n < samples; ++n) {
    const uint32_t before = fw.tick_count();
    while (fw.tick_count() == before) wait_tick();
    fw::Diagnostics t{};
    fw.diagnostics(&t);
    for (size_t i = 0; i < 4; ++i) {
      const double raw = static_cast<double>(t.beta_raw[i]) * to_rad;
      sum_c[i] += std::cos(raw);
      sum_s[i] += std::sin(raw);
    }
  }
  for (uint8_t i = 0; i < 4; ++i) {
    fw::ModuleCalibration c{};
    if ((out.result = fw.get_calibration(i, &c)) != link::Error::Ok) return out;
    const double mean = std::atan2(sum_s[i], sum_c[i]);
    out.mean_raw[i] = mean;
    // The correction the firmware will apply at this raw angle, without the offset.
    fw::ModuleCalibration no_offset = c;
    no_offset.offset = 0;
    const double corrected = static_cast<double>(fw::apply_calibration(no_offset, static_cast<float>(mean)));
    const double correction = htetro::sm::wrap_pi(mean - corrected);  // correction(mean) [rad]
    const double offset = htetro::sm::wrap_pi(mean - known_beta[i] - correction);
    c.offset = static_cast<int16_t>(std::lround(offset / static_cast<double>(fw::kCalUnitRad)));
    out.offset[i] = static_cast<double>(c.offset) * static_cast<double>(fw::kCalUnitRad);
    if ((out.result = fw.set_calibration(i, c)) != link::Error::Ok) return out;
  }
  out.result = fw.store_calibration();
  return out;
}

}  // namespace htetro::sim
