#include "htetro_sim/plant_devices.hpp"

#include <algorithm>
#include <cmath>

#include "drivers/amt20x.hpp"
#include "htetro/lock_points.hpp"

namespace htetro::sim {

PlantDevices::PlantDevices(htetro::Shape shape, const htetro::RobotParams<double>& params,
                           const host::SimConfig& config, const host::Pose2& start)
    : shape_(shape), config_(config), plant_(shape, params, config) {
  fw_.lock = fw::default_lock_table();
  wire_units(fw_.bus);
  plant_.reset(start, {0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < 4; ++i) encoders_.emplace_back(config.encoder, i, config.seed);
}

RoboClawLine::Unit& PlantDevices::unit(int module) {
  const size_t m = static_cast<size_t>(module);
  return lines_[wiring_.line[m] & 1].unit(wiring_.address[m]);
}

void PlantDevices::wire_units(const fw::BusConfig& wiring) {
  wiring_ = wiring;
  for (RoboClawLine& line : lines_) line.remove_units();
  for (size_t m = 0; m < 4; ++m) lines_[wiring_.line[m] & 1].add_unit(wiring_.address[m]);
  enc_position_.fill(0.0);
  counted_.fill(0);
}

void PlantDevices::roboclaw_rx(int line, uint8_t byte) {
  lines_[line & 1].write(&byte, 1);
}

bool PlantDevices::roboclaw_tx(int line, uint8_t* byte) {
  const int16_t b = lines_[line & 1].read();
  if (b < 0) return false;
  *byte = static_cast<uint8_t>(b);
  return true;
}

fw::hal::ByteStream& PlantDevices::roboclaw_stream(int line) {
  return lines_[line & 1];
}

void PlantDevices::spi_select(uint8_t cs) {
  selected_ = cs < 4 ? cs : -1;
  if (selected_ >= 0) spi_reply_[cs].clear();
}

void PlantDevices::spi_deselect() {
  selected_ = -1;
}

uint16_t PlantDevices::encoder_counts(int module) {
  const double r = encoders_[static_cast<size_t>(module)].read(plant_.beta(module));  // (-pi, pi]
  double turns = r / (2.0 * M_PI);
  if (turns < 0.0) turns += 1.0;
  return static_cast<uint16_t>(std::lround(turns * 4096.0) % 4096);
}

uint8_t PlantDevices::spi_exchange(uint8_t mosi) {
  if (selected_ < 0) return 0xFF;
  std::deque<uint8_t>& q = spi_reply_[selected_];
  const uint8_t miso = q.empty() ? fw::Amt20x::kBusy : q.front();
  if (!q.empty()) q.pop_front();
  if (q.empty()) {
    if (mosi == fw::Amt20x::kRdPos) {  // echo after one busy byte, then MSB, LSB
      const uint16_t c = encoder_counts(selected_);
      q.push_back(fw::Amt20x::kRdPos);
      q.push_back(static_cast<uint8_t>(c >> 8));
      q.push_back(static_cast<uint8_t>(c & 0xFF));
    } else if (mosi == fw::Amt20x::kSetZero) {
      q.push_back(fw::Amt20x::kZeroDone);
    }
  }
  return miso;
}

uint8_t PlantDevices::switches_closed() const {
  uint8_t closed = 0;
  for (uint8_t k = 0; k < htetro::kLockPointCount; ++k) {
    const htetro::LockPoint p = htetro::lock_point(k);
    const double h = plant_.hinge(p.hinge);
    const double tol = kSwitchToleranceDeg * M_PI / 180.0;
    bool at = std::fabs(htetro::sm::wrap_pi(h - p.angle_deg * M_PI / 180.0)) <= tol;
    if (p.alt_angle_deg != htetro::kNoAngle)
      at = at || std::fabs(htetro::sm::wrap_pi(h - p.alt_angle_deg * M_PI / 180.0)) <= tol;
    if (at) closed = static_cast<uint8_t>(closed | (1u << k));
  }
  return static_cast<uint8_t>(closed & ~forced_open_);
}

uint8_t PlantDevices::held_hinges() const {
  const uint8_t holding = static_cast<uint8_t>(magnets_ & switches_closed());
  uint8_t held = 0;
  for (uint8_t k = 0; k < htetro::kHingeCount; ++k) {
    if (holding & htetro::hinge_lock_group(k)) held = static_cast<uint8_t>(held | (1u << k));
  }
  return held;
}

void PlantDevices::update_latches() {
  const uint8_t holding = static_cast<uint8_t>(magnets_ & switches_closed());
  for (uint8_t s = 0; s < htetro::kLockPointCount; ++s) {
    if (!(holding & (1u << s))) continue;
    // The holding set pulls its hinge onto the nearer of its latch angles.
    const htetro::LockPoint p = htetro::lock_point(s);
    const double h = plant_.hinge(p.hinge);
    double a = p.angle_deg * M_PI / 180.0;
    if (p.alt_angle_deg != htetro::kNoAngle &&
        std::fabs(h - p.alt_angle_deg * M_PI / 180.0) < std::fabs(h - a)) {
      a = p.alt_angle_deg * M_PI / 180.0;
    }
    plant_.set_latch_angle(p.hinge, a);
  }
  plant_.set_locked_hinges(held_hinges());
}

void PlantDevices::jam_hinge(int k, bool jammed) {
  jammed_ = static_cast<uint8_t>(jammed ? (jammed_ | (1u << k)) : (jammed_ & ~(1u << k)));
  plant_.set_jammed_hinges(jammed_);
}

void PlantDevices::set_roboclaw_failure(int module, RoboClawLine::Failure f) {
  unit(module).failure = f;
}

void PlantDevices::force_switch_open(int k, bool open) {
  const uint8_t bit = static_cast<uint8_t>(1u << (k & 7));
  forced_open_ = static_cast<uint8_t>(open ? (forced_open_ | bit) : (forced_open_ & ~bit));
}

double PlantDevices::max_wheel_command() const {
  double m = 0.0;
  for (int i = 0; i < 4; ++i)
    m = std::max({m, std::fabs(plant_.left(i).command()), std::fabs(plant_.right(i).command())});
  return m;
}

uint32_t PlantDevices::drive_commands() const {
  uint32_t n = 0;
  for (int i = 0; i < 4; ++i) {
    const size_t m = static_cast<size_t>(i);
    n += lines_[wiring_.line[m] & 1].unit(wiring_.address[m]).drive_commands;
  }
  return n;
}

void PlantDevices::step(double dt) {
  const double to_rad = 2.0 * M_PI / counts_per_wheel_rev();  // wheel angle per encoder count [rad]
  std::array<double, 4> l{}, r{};
  for (int i = 0; i < 4; ++i) {
    const size_t k = static_cast<size_t>(i);
    const RoboClawLine::Unit& u = unit(i);
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    const double sl = (fw_.motor.invert_left_mask & bit) ? -1.0 : 1.0;
    const double sr = (fw_.motor.invert_right_mask & bit) ? -1.0 : 1.0;
    l[k] = sl * u.setpoint_m1 * to_rad;
    r[k] = sr * u.setpoint_m2 * to_rad;
  }
  plant_.set_wheel_commands(l, r);
  update_latches();
  plant_.step(dt);
  for (RoboClawLine& line : lines_) line.tx.clear();  // the fake logs every byte: keep memory flat
  time_ += dt;
  for (RoboClawLine& line : lines_) line.set_time(time_);  // ramps, serial timeouts
  for (int i = 0; i < 4; ++i) {
    const size_t k = static_cast<size_t>(i);
    const uint8_t bit = static_cast<uint8_t>(1u << i);
    const double sl = (fw_.motor.invert_left_mask & bit) ? -1.0 : 1.0;
    const double sr = (fw_.motor.invert_right_mask & bit) ? -1.0 : 1.0;
    const double rate[2] = {sl * plant_.left(i).rate(), sr * plant_.right(i).rate()};  // unit's sense [rad/s]
    RoboClawLine::Unit& u = unit(i);
    for (size_t side = 0; side < 2; ++side) {
      const size_t w = 2 * k + side;
      enc_position_[w] += rate[side] * dt / to_rad;
      const int64_t whole = std::llround(enc_position_[w]);
      u.count(static_cast<uint8_t>(side + 1), whole - counted_[w]);
      counted_[w] = whole;
    }
    u.measured_m1 = static_cast<int32_t>(std::lround(rate[0] / to_rad));
    u.measured_m2 = static_cast<int32_t>(std::lround(rate[1] / to_rad));
  }
}

}  // namespace htetro::sim
