#include "htetro_sim/sensors.hpp"

#include <cmath>

namespace htetro::host {

namespace sm = htetro::sm;

SteeringEncoder::SteeringEncoder(const EncoderConfig& c, int module, uint64_t seed)
    : config_(c),
      phase_(c.nonlinearity_phase[static_cast<size_t>(module)]),
      offset_(c.mount_offset[static_cast<size_t>(module)]),
      rng_(seed, 100 + static_cast<uint64_t>(module)) {}

double SteeringEncoder::read(double beta_true) {
  const double shaft = beta_true + offset_;
  double r = shaft + config_.nonlinearity_amp * std::sin(shaft + phase_) + rng_.gaussian(config_.noise_sigma);
  if (config_.bits > 0) {
    const double lsb = 2.0 * M_PI / std::ldexp(1.0, config_.bits);  // [rad per count]
    r = std::round(r / lsb) * lsb;
  }
  return sm::wrap_pi(r);
}

PoseSensor::PoseSensor(const PoseSensorConfig& c, uint64_t seed)
    : config_(c), rng_(seed, 200), event_rng_(seed, 201) {}

void PoseSensor::update(double t, const Pose2& truth) {
  // Sample times k / rate (with a tolerance of half a microsecond for t's rounding).
  while (static_cast<double>(next_index_) / config_.rate_hz <= t + 5e-7) {
    PoseMeasurement m;
    m.stamp = static_cast<double>(next_index_) / config_.rate_hz;
    ++next_index_;
    const double period = 1.0 / config_.rate_hz;
    if (config_.jump_rate > 0.0) {  // the offset decays over one period, then maybe a new jump
      const double decay = config_.jump_decay > 0.0 ? std::exp(-period / config_.jump_decay) : 0.0;
      jump_ = {jump_.x * decay, jump_.y * decay, jump_.theta * decay};
      if (event_rng_.uniform() < config_.jump_rate * period) {
        jump_.x += event_rng_.gaussian(config_.jump_xy_sigma);
        jump_.y += event_rng_.gaussian(config_.jump_xy_sigma);
        jump_.theta += event_rng_.gaussian(config_.jump_theta_sigma);
        ++jumps_;
      }
    }
    if (config_.dropout_rate > 0.0 && m.stamp >= dropout_until_ - 5e-7 &&
        event_rng_.uniform() < config_.dropout_rate * period) {
      dropout_until_ = m.stamp + config_.dropout_duration;
      ++dropouts_;
    }
    const double nx = rng_.gaussian(config_.noise_xy_sigma), ny = rng_.gaussian(config_.noise_xy_sigma);
    const double nt = rng_.gaussian(config_.noise_theta_sigma);
    if (m.stamp < dropout_until_ - 5e-7) continue;  // lost (its noise is drawn all the same)
    m.pose.x = truth.x + nx + jump_.x;
    m.pose.y = truth.y + ny + jump_.y;
    m.pose.theta = sm::wrap_pi(truth.theta + nt + jump_.theta);
    in_flight_.push_back(m);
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
