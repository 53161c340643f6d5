#include "htetro_sim/sensors.hpp"

#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

SteeringEncoder::SteeringEncoder(const EncoderConfig& c, int module, uint64_t seed)
    : config_(c),
      phase_(c.nonlinearity_phase[static_cast<size_t>(module)]),
      rng_(seed, 100 + static_cast<uint64_t>(module)) {}

double SteeringEncoder::read(double beta_true) {
  double r = beta_true + config_.nonlinearity_amp * std::sin(beta_true + phase_) +
             rng_.gaussian(config_.noise_sigma);
  if (config_.bits > 0) {
    const double lsb = 2.0 * M_PI / std::ldexp(1.0, config_.bits);  // [rad per count]
    r = std::round(r / lsb) * lsb;
  }
  return sm::wrap_pi(r);
}

PoseSensor::PoseSensor(const PoseSensorConfig& c, uint64_t seed) : config_(c), rng_(seed, 200) {}

void PoseSensor::update(double t, const Pose2& truth) {
  // Sample times k / rate (with a tolerance of half a microsecond for t's rounding).
  while (static_cast<double>(next_index_) / config_.rate_hz <= t + 5e-7) {
    PoseMeasurement m;
    m.stamp = static_cast<double>(next_index_) / config_.rate_hz;
    m.pose.x = truth.x + rng_.gaussian(config_.noise_xy_sigma);
    m.pose.y = truth.y + rng_.gaussian(config_.noise_xy_sigma);
    m.pose.theta = sm::wrap_pi(truth.theta + rng_.gaussian(config_.noise_theta_sigma));
    in_flight_.push_back(m);
    ++next_index_;
  }
  while (!in_flight_.empty() && in_flight_.front().stamp + config_.latency <= t + 5e-7) {
    arrived_ = in_flight_.front();
    in_flight_.pop_front();
  }
}

std::optional<PoseMeasurement> PoseSensor::take() {
  std::optional<PoseMeasurement> m = arrived_;
  arrived_.reset();
  return m;
}

}  // namespace htetro::host
