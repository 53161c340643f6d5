#include "avr_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

extern "C" {
#include <simavr/avr_eeprom.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_spi.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>
}

#include "app/config.hpp"
#include "drivers/calibration.hpp"
#include "fakes/fake_roboclaw.hpp"

namespace htetro::avrsim {

namespace {

constexpr uint64_t kPhysicsCycles = 16000;  // 1 ms at 16 MHz
constexpr uint16_t kGpior0 = 0x3E;
constexpr uint16_t kPinC = 0x26;
constexpr double kTwoPi = 6.283185307179586;

// Data-space addresses of UCSRnA and UBRRnL (UBRRnH = L + 1).
constexpr uint16_t kUcsrA[3] = {0xC0, 0xC8, 0xD0};
constexpr uint16_t kUbrrL[3] = {0xC4, 0xCC, 0xD4};

struct Ctx {
  AvrSim* sim;
  int n;
};

Ctx g_ctx_pool[16];  // stable addresses for the IRQ/timer params of one AvrSim at a time
int g_ctx_used = 0;

Ctx* make_ctx(AvrSim* s, int n) {
  Ctx* c = &g_ctx_pool[g_ctx_used++ % 16];
  c->sim = s;
  c->n = n;
  return c;
}

void gpior0_write(avr_t* avr, avr_io_addr_t addr, uint8_t v, void* param) {
  avr->data[addr] = v;
  static_cast<AvrSim*>(param)->on_gpior0(v);
}

void uart_out_cb(avr_irq_t*, uint32_t value, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->on_uart_out(c->n, static_cast<uint8_t>(value));
}
void uart_xon_cb(avr_irq_t*, uint32_t, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->on_uart_xon(c->n, true);
}
void uart_xoff_cb(avr_irq_t*, uint32_t, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->on_uart_xon(c->n, false);
}
void spi_out_cb(avr_irq_t*, uint32_t value, void* param) {
  static_cast<AvrSim*>(param)->on_spi_out(static_cast<uint8_t>(value));
}
void cs_pin_cb(avr_irq_t*, uint32_t value, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->on_cs_pin(c->n, value != 0);
}
void magnet_pin_cb(avr_irq_t*, uint32_t value, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->on_magnet_pin(c->n, value != 0);
}
avr_cycle_count_t physics_timer(avr_t*, avr_cycle_count_t when, void* param) {
  static_cast<AvrSim*>(param)->physics_step();
  return when + kPhysicsCycles;
}
avr_cycle_count_t reply_timer(avr_t*, avr_cycle_count_t, void* param) {
  auto* c = static_cast<Ctx*>(param);
  c->sim->deliver_replies(c->n);
  return 0;
}
void no_sleep(avr_t*, avr_cycle_count_t) {}

// simavr logs to stdout; keep stdout for the pty path / JSON: errors go to
// stderr, the rest ("Loaded ... .text") is dropped.
void quiet_logger(avr_t*, const int level, const char* format, va_list ap) {
  if (level <= LOG_ERROR) std::vfprintf(stderr, format, ap);
}

}  // namespace

// Two byte-level RoboClaw responders (firmware/fakes), one per line.
struct AvrSim::RoboClaws {
  fw::fake::RoboClawLine line[2];
  fw::FirmwareConfig cfg;
  std::array<uint32_t, 4> last_drive_count{};
  std::array<uint64_t, 4> last_drive_cycle{};
  Ctx* reply_ctx[2] = {nullptr, nullptr};
  fw::fake::RoboClawLine::Unit& unit(int m) {
    return line[cfg.bus.line[m]].unit(cfg.bus.address[m]);
  }
};

AvrSim::AvrSim(Options options)
    : opt_(std::move(options)),
      plant_(opt_.shape, htetro::RobotParams<double>(), opt_.sim.motor),
      rc_(std::make_unique<RoboClaws>()) {
  plant_.reset(opt_.start, {0.0, 0.0, 0.0, 0.0});
  for (int i = 0; i < 4; ++i) enc_models_.emplace_back(opt_.sim.encoder, i, opt_.sim.seed);
  if (opt_.close_shape_switches) {
    model_closed_ = fw::default_lock_table().shape[static_cast<int>(opt_.shape)].switches;
  }
}

AvrSim::~AvrSim() {
  if (avr_) avr_terminate(avr_);
}

bool AvrSim::load(std::string* error) {
  avr_global_logger_set(quiet_logger);
  elf_firmware_t fw;
  std::memset(&fw, 0, sizeof fw);
  if (elf_read_firmware(opt_.elf.c_str(), &fw) != 0) {
    *error = "cannot read ELF " + opt_.elf;
    return false;
  }
  avr_ = avr_make_mcu_by_name("atmega2560");
  if (!avr_) {
    *error = "simavr has no atmega2560";
    return false;
  }
  avr_init(avr_);
  avr_->frequency = frequency();
  avr_->log = 0;
  avr_load_firmware(avr_, &fw);
  avr_->sleep = no_sleep;

  data_size_ = fw.datasize;
  bss_size_ = fw.bsssize;
  flash_size_ = fw.flashsize;
  stack_top_ = 0x21FF;  // RAMEND
  end_addr_ = 0x200 + data_size_ + bss_size_;
#if ELF_SYMBOLS
  for (uint32_t i = 0; i < fw.symbolcount; ++i) {
    const avr_symbol_t* s = fw.symbol[i];
    if (std::strcmp(s->symbol, "_end") == 0) end_addr_ = s->addr & 0xFFFFu;  // where the stack paint starts
  }
#endif

  
  // byte short of the section), flash = .text + .data.
  // simavr's bsssize misses .noinit (the saved MCUSR); avr-size counts it in bss.
  if (end_addr_ > 0x200u + data_size_) bss_size_ = end_addr_ - 0x200u - data_size_;

  avr_register_io_write(avr_, kGpior0, gpior0_write, this);
  for (int n = 0; n < 3; ++n) {
    const char name = static_cast<char>('0' + n);
    uint32_t flags = 0;
    avr_ioctl(avr_, AVR_IOCTL_UART_GET_FLAGS(name), &flags);
    flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr_, AVR_IOCTL_UART_SET_FLAGS(name), &flags);
    Ctx* c = make_ctx(this, n);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ(name), UART_IRQ_OUTPUT), uart_out_cb, c);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ(name), UART_IRQ_OUT_XON), uart_xon_cb, c);
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ(name), UART_IRQ_OUT_XOFF), uart_xoff_cb, c);
  }
  rc_->reply_ctx[0] = make_ctx(this, 0);
  rc_->reply_ctx[1] = make_ctx(this, 1);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_OUTPUT), spi_out_cb, this);
  for (int pin = 0; pin < 4; ++pin) {
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('L'), pin), cs_pin_cb, make_ctx(this, pin));
  }
  // Magnets PA0..PA6: one notify per pin would need 7 contexts; PIN_ALL gives the port.
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('A'), IOPORT_IRQ_PIN_ALL), magnet_pin_cb,
                          make_ctx(this, -1));

  if (opt_.preload_calibration) {
    static uint8_t image[fw::kCalImageSize];
    fw::encode_calibration(fw::identity_calibration(), image);
    avr_eeprom_desc_t d;
    d.ee = image;
    d.offset = fw::kCalEepromAddress;
    d.size = fw::kCalImageSize;
    avr_ioctl(avr_, AVR_IOCTL_EEPROM_SET, &d);
  }
  drive_switch_pins();
  avr_cycle_timer_register(avr_, kPhysicsCycles, physics_timer, this);
  return true;
}

bool AvrSim::run_for_us(uint64_t us) {
  const uint64_t target = avr_->cycle + us * (frequency() / 1000000u);
  do {
    const int st = avr_run(avr_);
    if (st == cpu_Done || st == cpu_Crashed) return false;
    if (avr_->pc == 0) {
      ++resets_;  // watchdog (or other) reset: the core restarts at 0
      cs_low_ = -1;
      xon_ = {{true, true, true}};
    }
  } while (avr_->cycle < target);
  return true;
}

uint64_t AvrSim::cycle() const { return avr_ ? avr_->cycle : 0; }
double AvrSim::time_s() const { return static_cast<double>(cycle()) / frequency(); }

void AvrSim::host_write(const uint8_t* data, size_t n) {
  host_in_.insert(host_in_.end(), data, data + n);
  feed_uart(0);
}

void AvrSim::feed_uart(int n) {
  std::deque<uint8_t>& q = (n == 0) ? host_in_ : uart_fifo_[static_cast<size_t>(n)];
  avr_irq_t* in = avr_io_getirq(avr_, AVR_IOCTL_UART_GETIRQ(static_cast<char>('0' + n)), UART_IRQ_INPUT);
  while (xon_[static_cast<size_t>(n)] && !q.empty()) {
    const uint8_t b = q.front();
    q.pop_front();
    if (n == 0) ++stats_.host_bytes_in;
    avr_raise_irq(in, b);
  }
}

void AvrSim::on_uart_xon(int n, bool on) {
  const bool was = xon_[static_cast<size_t>(n)];
  xon_[static_cast<size_t>(n)] = on;
  if (on && !was) feed_uart(n);
}

double AvrSim::byte_time_s(int n) const {
  const uint16_t ubrr = static_cast<uint16_t>(avr_->data[kUbrrL[n]] | ((avr_->data[kUbrrL[n] + 1] & 0x0F) << 8));
  const bool u2x = (avr_->data[kUcsrA[n]] & 0x02) != 0;
  const double baud = static_cast<double>(frequency()) / ((u2x ? 8.0 : 16.0) * (ubrr + 1.0));
  return 10.0 / baud;  // 8N1 on the wire (simavr paces 11 bits; the figure uses the real 10)
}

void AvrSim::on_uart_out(int n, uint8_t b) {
  if (n == 0) {
    ++stats_.host_bytes_out;
    if (on_host_byte) on_host_byte(b);
    return;
  }
  const int line = n - 1;
  ++bus_bytes_cur_[static_cast<size_t>(line)];
  const uint64_t bt = static_cast<uint64_t>(byte_time_s(n) * frequency());
  const uint64_t start = std::max<uint64_t>(avr_->cycle, line_tx_end_[static_cast<size_t>(line)]);
  line_tx_end_[static_cast<size_t>(line)] = start + bt;
  fw::fake::RoboClawLine& l = rc_->line[line];
  const size_t before = l.rx.size();
  l.write(&b, 1);
  l.tx.clear();
  if (l.rx.size() > before && !reply_pending_[static_cast<size_t>(line)]) {
    ++stats_.roboclaw_requests;
    reply_pending_[static_cast<size_t>(line)] = true;
    // The unit answers once the request's last byte is off the wire.
    const uint64_t when = line_tx_end_[static_cast<size_t>(line)] - avr_->cycle;
    avr_cycle_timer_register(avr_, when ? when : 1, reply_timer, rc_->reply_ctx[line]);
  }
}

void AvrSim::deliver_replies(int line) {
  reply_pending_[static_cast<size_t>(line)] = false;
  fw::fake::RoboClawLine& l = rc_->line[line];
  std::deque<uint8_t>& q = uart_fifo_[static_cast<size_t>(line + 1)];
  bus_bytes_cur_[static_cast<size_t>(line)] += static_cast<uint32_t>(l.rx.size());
  q.insert(q.end(), l.rx.begin(), l.rx.end());
  l.rx.clear();
  feed_uart(line + 1);
}

void AvrSim::on_cs_pin(int pin, bool high) {
  if (!high) {
    cs_low_ = pin;
    enc_state_[static_cast<size_t>(pin)] = 0;
  } else if (cs_low_ == pin) {
    cs_low_ = -1;
    enc_state_[static_cast<size_t>(pin)] = 0;
  }
}

void AvrSim::on_magnet_pin(int, bool) { magnets_ = static_cast<uint8_t>(avr_->data[0x22] & 0x7F); }  // PORTA

void AvrSim::on_spi_out(uint8_t b) {
  ++stats_.spi_bytes;
  ++spi_bytes_cur_;
  uint8_t reply = 0xFF;  // nobody selected: MISO pulled up
  if (cs_low_ >= 0) {
    const size_t m = static_cast<size_t>(cs_low_);
    uint8_t& st = enc_state_[m];
    reply = 0xA5;  // busy / idle
    if (b == 0x10) {  // rd_pos: latch the position, echo on the next byte
      const double beta = enc_models_[m].read(plant_.beta(static_cast<int>(m)));
      double u = std::fmod(beta, kTwoPi);
      if (u < 0) u += kTwoPi;
      enc_latched_[m] = static_cast<uint16_t>(std::lround(u / kTwoPi * 4096.0) & 0x0FFF);
      st = 1;
    } else if (b == 0x70) {
      st = 4;
    } else if (st == 1) {
      reply = 0x10;
      st = 2;
    } else if (st == 2) {
      reply = static_cast<uint8_t>(enc_latched_[m] >> 8);
      st = 3;
    } else if (st == 3) {
      reply = static_cast<uint8_t>(enc_latched_[m] & 0xFF);
      st = 0;
    } else if (st == 4) {
      reply = 0x80;
      st = 0;
    }
  }
  avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_INPUT), reply);
}

void AvrSim::on_gpior0(uint8_t v) {
  const uint64_t c = avr_->cycle;
  switch (v) {
    case 0x01:
      if (first_tick_seen_) {
        for (size_t l = 0; l < 2; ++l) stats_.bus_bytes_per_tick[l].push_back(bus_bytes_cur_[l]);
        stats_.spi_bytes_per_tick.push_back(spi_bytes_cur_);
      }
      first_tick_seen_ = true;
      bus_bytes_cur_ = {};
      spi_bytes_cur_ = 0;
      stats_.tick_starts.push_back(c);
      loop_begin_ = c;
      in_loop_ = true;
      break;
    case 0x02:
      if (in_loop_) stats_.loop_cycles.push_back(c - loop_begin_);
      in_loop_ = false;
      if (on_tick_end) on_tick_end();
      break;
    case 0x11:
      core_begin_ = c;
      in_core_ = true;
      break;
    case 0x12:
      if (in_core_) stats_.core_cycles.push_back(c - core_begin_);
      in_core_ = false;
      break;
    default: break;
  }
}

void AvrSim::force_switch_open(int k, bool open) {
  switch_forced_open_[static_cast<size_t>(k)] = open;
  drive_switch_pins();
}

uint8_t AvrSim::switches_closed() const {
  uint8_t m = 0;
  for (int k = 0; k < 7; ++k) {
    if ((model_closed_ & (1u << k)) && !switch_forced_open_[static_cast<size_t>(k)]) m |= static_cast<uint8_t>(1u << k);
  }
  return m;
}

void AvrSim::drive_switch_pins() {
  const uint8_t closed = switches_closed();
  for (int k = 0; k < 7; ++k) {
    const uint8_t level = (closed & (1u << k)) ? 0 : 1;  // closed pulls to ground, open: pull-up
    // Drive on a change of the model, and again whenever the PINC byte
    // differs (the firmware's pull-up writes to PORTC touch it).
    if (pin_level_[static_cast<size_t>(k)] != level || ((avr_->data[kPinC] >> k) & 1) != level) {
      pin_level_[static_cast<size_t>(k)] = level;
      avr_irq_t* pin = avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('C'), k);
      // The IRQ filters repeats of its last value, which the pull-up write
      // may have set: raise the other level first (a 0-cycle glitch the
      // firmware never samples), then the wanted one.
      avr_raise_irq(pin, level ^ 1);
      avr_raise_irq(pin, level);
    }
  }
}

void AvrSim::set_roboclaw_failure(int module, RoboClawFailure f) {
  using F = fw::fake::RoboClawLine::Failure;
  rc_->unit(module).failure = (f == RoboClawFailure::Silent) ? F::Silent : (f == RoboClawFailure::BadCrc ? F::BadCrc : F::None);
}

bool AvrSim::all_wheel_commands_zero() const {
  for (size_t i = 0; i < 4; ++i) {
    if (cmd_left_[i] != 0.0 || cmd_right_[i] != 0.0) return false;
  }
  return true;
}

void AvrSim::sync_wheels_from_roboclaws() {
  const float cpr = rc_->cfg.motor.counts_per_wheel_rev();
  for (int m = 0; m < 4; ++m) {
    auto& u = rc_->unit(m);
    const size_t i = static_cast<size_t>(m);
    if (u.drive_commands != rc_->last_drive_count[i]) {
      rc_->last_drive_count[i] = u.drive_commands;
      rc_->last_drive_cycle[i] = avr_->cycle;
    }
    double l = u.speed_m1 * kTwoPi / cpr;
    double r = u.speed_m2 * kTwoPi / cpr;
    if (rc_->cfg.motor.invert_left_mask & (1u << m)) l = -l;
    if (rc_->cfg.motor.invert_right_mask & (1u << m)) r = -r;
    // The unit's own serial timeout (cmd 14, tenths of a second) stops it.
    if (u.serial_timeout > 0 &&
        avr_->cycle - rc_->last_drive_cycle[i] > static_cast<uint64_t>(u.serial_timeout) * frequency() / 10u) {
      l = r = 0.0;
    }
    cmd_left_[i] = l;
    cmd_right_[i] = r;
  }
}

void AvrSim::physics_step() {
  const double dt = static_cast<double>(kPhysicsCycles) / frequency();
  sync_wheels_from_roboclaws();
  plant_.set_wheel_commands(cmd_left_, cmd_right_);
  plant_.step(dt);
  const float cpr = rc_->cfg.motor.counts_per_wheel_rev();
  for (int m = 0; m < 4; ++m) {
    const size_t i = static_cast<size_t>(m);
    double dl = plant_.left(m).rate() * dt * cpr / kTwoPi;
    double dr = plant_.right(m).rate() * dt * cpr / kTwoPi;
    if (rc_->cfg.motor.invert_left_mask & (1u << m)) dl = -dl;
    if (rc_->cfg.motor.invert_right_mask & (1u << m)) dr = -dr;
    counts_[2 * i] += dl;
    counts_[2 * i + 1] += dr;
    auto& u = rc_->unit(m);
    u.enc_m1 = static_cast<int32_t>(std::llround(counts_[2 * i]));
    u.enc_m2 = static_cast<int32_t>(std::llround(counts_[2 * i + 1]));
  }
  drive_switch_pins();
  for (int n = 0; n < 3; ++n) feed_uart(n);
}

uint32_t AvrSim::stack_area_bytes() const { return stack_top_ - end_addr_ + 1; }

uint32_t AvrSim::stack_high_water_bytes() const {
  uint32_t unused = 0;
  for (uint32_t a = end_addr_; a <= stack_top_ && avr_->data[a] == 0xC5; ++a) ++unused;
  return stack_area_bytes() - unused;
}

}  // namespace htetro::avrsim
