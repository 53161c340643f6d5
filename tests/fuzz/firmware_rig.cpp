#include "firmware_rig.hpp"

#include <cmath>
#include <cstdio>

#include "app/firmware.hpp"
#include "app/link_server.hpp"
#include "drivers/calibration.hpp"
#include "drivers/units.hpp"
#include "fake_encoders.hpp"
#include "fake_hal.hpp"
#include "htetro/link/link.hpp"
#include "htetro_sim/roboclaw_model.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace htetro_fuzz {

namespace fw = htetro::fw;
namespace hl = htetro::link;

namespace {

constexpr uint32_t kPollUs = 1000;  ///< one main-loop pass per simulated ms
constexpr uint32_t kTickUs = 20000;
/// Magnets of each hinge's lock points (fw::default_lock_table(): block 1,
/// block 3, block 4).
constexpr uint8_t kHingeMagnets[3] = {0x03, 0x1C, 0x60};
constexpr float kRateSlack = 1e-4f;  ///< float rounding of the limits [rad/s]

float max_abs(const fw::WheelSet& w) {
  float m = 0.0f;
  for (int i = 0; i < 4; ++i) m = std::fmax(m, std::fmax(std::fabs(w.left[i]), std::fabs(w.right[i])));
  return m;
}

/// The commands that may feed the firmware's command watchdog (the motion
/// commands, Stop, a hinge move's keep-alive: docs/protocol.md). Hello,
/// ClearFaults, parameters and the lock commands never do, so a stream of
/// them must not keep a wheel turning; whether the firmware accepts a
/// command is not looked at (a refused one counts: the check stays sound).
bool feeds_watchdog(hl::MsgType t) {
  switch (t) {
    case hl::MsgType::Twist:
    case hl::MsgType::IcrTwist:
    case hl::MsgType::Stop:
    case hl::MsgType::DriveModule:
    case hl::MsgType::DriveAll:
    case hl::MsgType::MoveHinge:
      return true;
    default:
      return false;
  }
}

/// The board: the firmware fixture's wiring (tests/firmware/firmware_fixture.hpp)
/// with the host link fed by the script.
class Rig {
 public:
  Rig()
      : hal_{{&line0_, &line1_}, &host_, &spi_, &magnets_, &switches_, &clock_, &ticks_, &storage_, &sys_},
        fw_(hal_, encoder_),
        server_(fw_, host_) {
    line0_.add_unit(0x80);
    line0_.add_unit(0x81);
    line1_.add_unit(0x82);
    line1_.add_unit(0x83);
    fw::store_calibration(storage_, fw::identity_calibration());
    clock_.now_us = 1000000;
    fw_.begin();
    last_command_us_ = clock_.now_us;
  }

  void push(const uint8_t* b, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      host_.rx.push_back(b[i]);
      // The rig's own decoder: does a well-formed command reach the firmware?
      if (shadow_.feed(b[i]) != hl::FrameStatus::Frame) continue;
      hl::Command c;
      if (hl::parse_command(shadow_.payload(), shadow_.payload_size(), &c).ok() && feeds_watchdog(c.type))
        command_in_flight_ = true;
    }
  }
  void send_command(const uint8_t* payload, size_t n) {
    uint8_t p[hl::kMaxPayload];
    for (size_t i = 0; i < n; ++i) p[i] = payload[i];
    if (n >= 3) {
      p[1] = static_cast<uint8_t>(seq_ & 0xFF);
      p[2] = static_cast<uint8_t>(seq_ >> 8);
      ++seq_;
    }
    last_frame_size_ = hl::encode_frame(p, n, last_frame_, sizeof last_frame_);
    push(last_frame_, last_frame_size_);
  }
  void replay() { push(last_frame_, last_frame_size_); }

  /// Runs ms main-loop passes; false once an invariant broke.
  bool run_ms(uint32_t ms) {
    for (uint32_t k = 0; k < ms; ++k) {
      if (elapsed_us_ >= static_cast<uint64_t>(kMaxScriptMs) * 1000u) return true;
      if (!pass()) return false;
    }
    return true;
  }

  void set_switches(uint8_t closed) { switches_.closed = closed; }
  uint8_t lock_switches(uint8_t shape) const {
    return fw_.config().lock.shape[shape % htetro::kShapeCount].switches;
  }
  void set_encoder(uint8_t module, uint8_t status, uint16_t counts) {
    static const fw::EncoderStatus kStatus[3] = {fw::EncoderStatus::Ok, fw::EncoderStatus::Timeout,
                                                 fw::EncoderStatus::Parity};
    encoder_.status[module & 3] = kStatus[status % 3];
    encoder_.counts[module & 3] = static_cast<uint16_t>(counts % encoder_.cpt);
  }

  /// Silent until the watchdog must have stopped everything (or the cap).
  bool settle() {
    const uint32_t need_us = watchdog_limit_us() + 3 * kTickUs;
    while (host_.rx.size() > 0 || clock_.now_us - last_command_us_ <= need_us) {
      if (!pass()) return false;
    }
    return true;
  }

  RigResult& result() { return result_; }

 private:
  uint32_t watchdog_limit_us() const {
    return static_cast<uint32_t>(fw_.config().safety.command_timeout_ms) * 1000u + 2 * kTickUs;
  }

  bool fail(const char* name, const char* fmt, double a, double b) {
    char detail[160];
    std::snprintf(detail, sizeof detail, fmt, a, b);
    result_.violation =
        std::string(name) + ": " + detail + " (tick " + std::to_string(fw_.tick_count()) + ")";
    return false;
  }

  float param(hl::ParamId id) const {
    float v = 0.0f;
    fw_.get_param(id, &v);
    return v;
  }

  /// One main-loop pass: 1 ms of time, the link server, the firmware, the
  /// invariants.
  bool pass() {
    const uint8_t magnets_before = magnets_.mask;
    const fw::WheelSet out_before = fw_.output();
    const bool moving_hinge_before = fw_.mode() == htetro::link::RunMode::Transform;
    const uint8_t hinge_before = fw_.mover().hinge();

    clock_.advance_us(kPollUs);
    elapsed_us_ += kPollUs;
    line0_.set_time(static_cast<double>(elapsed_us_) * 1e-6);
    line1_.set_time(static_cast<double>(elapsed_us_) * 1e-6);
    since_tick_us_ += kPollUs;
    if (since_tick_us_ >= kTickUs) {
      since_tick_us_ -= kTickUs;
      ticks_.pending = static_cast<uint8_t>(ticks_.pending + 1);
    }
    const uint32_t ticks_before = fw_.tick_count();
    server_.poll();
    fw_.poll();
    // What the firmware wrote is not needed: keep memory bounded.
    host_.tx.clear();
    line0_.tx.clear();
    line1_.tx.clear();
    spi_.log.clear();
    if (command_in_flight_) {
      // A motion command may have been handled in this pass (the server
      // takes one frame a pass; the others wait in the queue).
      last_command_us_ = clock_.now_us;
      if (host_.rx.empty()) command_in_flight_ = false;
    }

    const fw::WheelSet& out = fw_.output();
    const htetro::link::RunMode mode = fw_.mode();
    result_.modes_seen = static_cast<uint8_t>(result_.modes_seen | (1u << static_cast<uint8_t>(mode)));
    result_.locked_seen = result_.locked_seen || fw_.lock().locked();
    result_.accepted = server_.accepted();
    result_.rejected = server_.rejected();
    if (fw_.tick_count() != ticks_before) {
      ++result_.ticks;
      if (!fw::all_zero(out)) ++result_.moving_ticks;
    }
    const bool moving_hinge = mode == htetro::link::RunMode::Transform || moving_hinge_before;

    // wheel_limit
    const float peak = max_abs(out);
    const float rate_max = std::fmin(param(hl::ParamId::WheelRateMax), hl::kHardWheelRateMax);
    if (!(peak <= rate_max + kRateSlack)) {
      return fail("wheel_limit", "commanded %.4f rad/s, limit %.4f rad/s", peak, rate_max);
    }
    const float qpps_per_rad = fw::qpps_per_rad_s(fw_.config().motor.counts_per_wheel_rev());
    const double qpps_cap =
        std::ceil(static_cast<double>(hl::kHardWheelRateMax) * static_cast<double>(qpps_per_rad)) + 1.0;
    for (int m = 0; m < 4; ++m) {
      const htetro::sim::RoboClawLine::Unit& u =
          (m < 2 ? line0_ : line1_).unit(static_cast<uint8_t>(0x80 + m));
      const double q =
          std::fmax(std::fabs(static_cast<double>(u.speed_m1)), std::fabs(static_cast<double>(u.speed_m2)));
      if (q > qpps_cap)
        return fail("wheel_limit", "a RoboClaw unit commanded %.0f QPPS, cap %.0f QPPS", q, qpps_cap);
    }
    // unlocked_drive
    if (peak > 0.0f && !moving_hinge && !fw_.lock().locked()) {
      const float manual = param(hl::ParamId::ManualWheelRate);
      if (manual <= 0.0f)
        return fail("unlocked_drive", "wheels at %.4f rad/s while unlocked, manual_wheel_rate %.4f", peak,
                    manual);
      if (peak > manual + kRateSlack) {
        return fail("wheel_limit", "manual drive at %.4f rad/s, manual limit %.4f rad/s", peak, manual);
      }
    }
    // magnet_off
    const uint8_t switched_off = static_cast<uint8_t>(magnets_before & ~magnets_.mask);
    if (magnets_before != 0xFF && switched_off != 0 && (!fw::all_zero(out_before) || !fw::all_zero(out))) {
      const uint8_t allowed = moving_hinge && hinge_before < 3 ? kHingeMagnets[hinge_before] : 0;
      if ((switched_off & ~allowed) != 0) {
        return fail("magnet_off", "magnet mask %.0f switched off, wheels at %.4f rad/s", switched_off,
                    std::fmax(max_abs(out_before), peak));
      }
    }
    // watchdog
    const uint32_t silent_us = clock_.now_us - last_command_us_;
    if (silent_us > watchdog_limit_us()) {
      if (peak != 0.0f)
        return fail("watchdog", "%.0f ms without a command, wheels at %.4f rad/s", silent_us / 1000.0, peak);
      if (silent_us > watchdog_limit_us() + kTickUs) {  // the zero speeds have been on the bus for a tick
        for (int m = 0; m < 4; ++m) {
          const htetro::sim::RoboClawLine::Unit& u =
              (m < 2 ? line0_ : line1_).unit(static_cast<uint8_t>(0x80 + m));
          if (u.speed_m1 != 0 || u.speed_m2 != 0) {
            return fail("watchdog", "%.0f ms without a command, RoboClaw unit %.0f still driven",
                        silent_us / 1000.0, static_cast<double>(m));
          }
        }
      }
    }
    return true;
  }

  htetro::sim::RoboClawLine line0_, line1_;
  fw::fake::ByteStream host_;
  fw::fake::Spi spi_;
  fw::fake::Magnets magnets_;
  fw::fake::Switches switches_;
  fw::fake::Clock clock_;
  htetro::sim::SitlTicks ticks_;
  fw::fake::Storage storage_;
  fw::fake::System sys_;
  fw::fake::Encoder encoder_;
  fw::hal::Hal hal_;
  fw::Firmware fw_;
  fw::LinkServer server_;

  hl::FrameDecoder shadow_;
  bool command_in_flight_ = false;
  uint32_t last_command_us_ = 0;
  uint64_t elapsed_us_ = 0;
  uint32_t since_tick_us_ = 0;
  uint16_t seq_ = 1;
  uint8_t last_frame_[hl::kMaxWireFrame] = {};
  size_t last_frame_size_ = 0;
  RigResult result_;
};

}  // namespace

RigResult run_firmware_input(const uint8_t* data, size_t size) {
  Rig rig;
  size_t i = 0;
  auto next = [&](uint8_t* out) {
    if (i >= size) return false;
    *out = data[i++];
    return true;
  };
  bool ok = true;
  uint8_t op = 0, a = 0, b = 0, c = 0;
  while (ok && next(&op)) {
    switch (op % 8) {
      case kRaw: {
        if (!next(&a)) break;
        const size_t n = 1u + a % 48u;
        const size_t k = n < size - i ? n : size - i;
        rig.push(data + i, k);
        i += k;
        break;
      }
      case kCommand: {
        if (!next(&a)) break;
        const size_t n = 1u + a % hl::kMaxPayload;
        const size_t k = n < size - i ? n : size - i;
        if (k > 0) rig.send_command(data + i, k);
        i += k;
        break;
      }
      case kWait:
        if (next(&a)) ok = rig.run_ms(1u + a);
        break;
      case kSwitches:
        if (next(&a)) rig.set_switches(static_cast<uint8_t>(a & 0x7F));
        break;
      case kLockSwitches:
        if (next(&a)) rig.set_switches(rig.lock_switches(a));
        break;
      case kEncoder:
        if (next(&a) && next(&b) && next(&c))
          rig.set_encoder(a & 3, static_cast<uint8_t>(a >> 2), static_cast<uint16_t>(b | c << 8));
        break;
      case kReplay:
        rig.replay();
        break;
      case kSilence:
        ok = rig.run_ms(300);
        break;
    }
  }
  if (ok) rig.settle();
  return rig.result();
}

Script& Script::raw(const std::vector<uint8_t>& bytes) {
  size_t at = 0;
  while (at < bytes.size()) {
    const size_t n = bytes.size() - at < 48 ? bytes.size() - at : 48;
    b_.push_back(kRaw);
    b_.push_back(static_cast<uint8_t>(n - 1));
    b_.insert(b_.end(), bytes.begin() + static_cast<long>(at), bytes.begin() + static_cast<long>(at + n));
    at += n;
  }
  return *this;
}
Script& Script::command(const std::vector<uint8_t>& payload) {
  b_.push_back(kCommand);
  b_.push_back(static_cast<uint8_t>(payload.size() - 1));
  b_.insert(b_.end(), payload.begin(), payload.end());
  return *this;
}
Script& Script::wait_ms(uint32_t ms) {
  while (ms > 0) {
    const uint32_t n = ms < 256 ? ms : 256;
    b_.push_back(kWait);
    b_.push_back(static_cast<uint8_t>(n - 1));
    ms -= n;
  }
  return *this;
}
Script& Script::switches(uint8_t closed) {
  b_.push_back(kSwitches);
  b_.push_back(closed);
  return *this;
}
Script& Script::lock_switches(uint8_t shape) {
  b_.push_back(kLockSwitches);
  b_.push_back(shape);
  return *this;
}
Script& Script::encoder(uint8_t module, uint8_t status, uint16_t counts) {
  b_.push_back(kEncoder);
  b_.push_back(static_cast<uint8_t>((module & 3) | (status << 2)));
  b_.push_back(static_cast<uint8_t>(counts & 0xFF));
  b_.push_back(static_cast<uint8_t>(counts >> 8));
  return *this;
}
Script& Script::replay() {
  b_.push_back(kReplay);
  return *this;
}
Script& Script::silence() {
  b_.push_back(kSilence);
  return *this;
}

}  // namespace htetro_fuzz
