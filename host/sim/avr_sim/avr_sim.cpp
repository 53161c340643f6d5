#include "avr_sim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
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

#include "elf_firmware.hpp"
}

#include "drivers/calibration.hpp"

namespace htetro::avrsim {

namespace {

constexpr uint64_t kPhysicsCycles = 16000;  // 1 ms at 16 MHz
constexpr uint16_t kGpior0 = 0x3E;
constexpr uint16_t kPinC = 0x26;
constexpr uint16_t kPortA = 0x22;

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
void magnet_pin_cb(avr_irq_t*, uint32_t, void* param) {
  static_cast<AvrSim*>(param)->on_magnet_pin();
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

// simavr's AVR_IOCTL_* macros pack four chars into an int; avr_ioctl() and
// avr_io_getirq() take that same 32-bit code as uint32_t (every code is positive).
constexpr uint32_t ioctl_code(int simavr_ioctl) {
  return static_cast<uint32_t>(simavr_ioctl);
}

}  // namespace

AvrSim::AvrSim(Options options)
    : opt_(std::move(options)), dev_(opt_.shape, htetro::RobotParams<double>(), opt_.sim, opt_.start) {
  if (!opt_.close_shape_switches) {
    for (int k = 0; k < 7; ++k) dev_.force_switch_open(k, true);
  }
}

AvrSim::~AvrSim() {
  if (!profile_path_.empty()) write_profile();
  if (avr_) avr_terminate(avr_);
}

void AvrSim::write_profile() const {
  FILE* f = std::fopen(profile_path_.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "htetro-avr-sim: cannot write the profile %s\n", profile_path_.c_str());
    return;
  }
  const char* names[5] = {"tick", "link", "bus", "other", "core"};
  for (size_t r = 0; r < profile_.size(); ++r) {
    for (size_t a = 0; a < profile_[r].size(); ++a) {
      if (profile_[r][a])
        std::fprintf(f, "%s %zx %llu\n", names[r], a * 2, static_cast<unsigned long long>(profile_[r][a]));
    }
  }
  std::fclose(f);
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
    free_firmware(&fw, nullptr);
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
  // Static RAM = .data + .bss (+ .noinit), flash = .text + .data.
  // simavr's bsssize misses .noinit (the saved MCUSR); avr-size counts it in bss.
  if (end_addr_ > 0x200u + data_size_) bss_size_ = end_addr_ - 0x200u - data_size_;
  free_firmware(&fw, avr_);

  avr_register_io_write(avr_, kGpior0, gpior0_write, this);
  for (int n = 0; n < 3; ++n) {
    const char name = static_cast<char>('0' + n);
    uint32_t flags = 0;
    avr_ioctl(avr_, ioctl_code(AVR_IOCTL_UART_GET_FLAGS(name)), &flags);
    flags &= ~static_cast<uint32_t>(AVR_UART_FLAG_STDIO | AVR_UART_FLAG_POLL_SLEEP);
    avr_ioctl(avr_, ioctl_code(AVR_IOCTL_UART_SET_FLAGS(name)), &flags);
    Ctx* c = make_ctx(this, n);
    avr_irq_register_notify(avr_io_getirq(avr_, ioctl_code(AVR_IOCTL_UART_GETIRQ(name)), UART_IRQ_OUTPUT),
                            uart_out_cb, c);
    avr_irq_register_notify(avr_io_getirq(avr_, ioctl_code(AVR_IOCTL_UART_GETIRQ(name)), UART_IRQ_OUT_XON),
                            uart_xon_cb, c);
    avr_irq_register_notify(avr_io_getirq(avr_, ioctl_code(AVR_IOCTL_UART_GETIRQ(name)), UART_IRQ_OUT_XOFF),
                            uart_xoff_cb, c);
  }
  reply_ctx_[0] = make_ctx(this, 0);
  reply_ctx_[1] = make_ctx(this, 1);
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_OUTPUT), spi_out_cb, this);
  for (int pin = 0; pin < 4; ++pin) {
    avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('L'), pin), cs_pin_cb,
                            make_ctx(this, pin));
  }
  // Magnets PA0..PA6: one notify per pin would need 7 contexts; PIN_ALL gives the port.
  avr_irq_register_notify(avr_io_getirq(avr_, AVR_IOCTL_IOPORT_GETIRQ('A'), IOPORT_IRQ_PIN_ALL),
                          magnet_pin_cb, this);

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
  const bool profile = !profile_path_.empty();
  if (profile && profile_[0].empty()) {
    for (auto& v : profile_) v.assign(0x20000, 0);  // 256 KB of flash in words
  }
  do {
    const uint32_t pc = avr_->pc;
    const uint64_t c0 = avr_->cycle;
    // The region before the instruction (a marker write counts to the region it leaves).
    const size_t region = in_core_ ? 4 : (in_loop_ ? 0 : (in_link_ ? 1 : (in_bus_poll_ ? 2 : 3)));
    const int st = avr_run(avr_);
    if (profile && pc / 2 < profile_[region].size()) profile_[region][pc / 2] += avr_->cycle - c0;
    if (st == cpu_Done || st == cpu_Crashed) return false;
    if (avr_->pc == 0) {
      ++resets_;  // watchdog (or other) reset: the core restarts at 0
      cs_low_ = -1;
      dev_.spi_deselect();
      xon_ = {{true, true, true}};
    }
  } while (avr_->cycle < target);
  return true;
}

uint64_t AvrSim::cycle() const {
  return avr_ ? avr_->cycle : 0;
}
double AvrSim::time_s() const {
  return static_cast<double>(cycle()) / frequency();
}

void AvrSim::host_write(const uint8_t* data, size_t n) {
  host_in_.insert(host_in_.end(), data, data + n);
  feed_uart(0);
}

void AvrSim::feed_uart(int n) {
  std::deque<uint8_t>& q = (n == 0) ? host_in_ : uart_fifo_[static_cast<size_t>(n)];
  avr_irq_t* in =
      avr_io_getirq(avr_, ioctl_code(AVR_IOCTL_UART_GETIRQ(static_cast<char>('0' + n))), UART_IRQ_INPUT);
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
  const uint16_t ubrr =
      static_cast<uint16_t>(avr_->data[kUbrrL[n]] | ((avr_->data[kUbrrL[n] + 1] & 0x0F) << 8));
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
  const size_t l = static_cast<size_t>(line);
  ++bus_bytes_cur_[l];
  const uint64_t bt = static_cast<uint64_t>(byte_time_s(n) * frequency());
  const uint64_t start = std::max<uint64_t>(avr_->cycle, line_tx_end_[l]);
  line_tx_end_[l] = start + bt;
  dev_.roboclaw_rx(line, b);
  const size_t before = reply_[l].size();
  uint8_t r = 0;
  while (dev_.roboclaw_tx(line, &r)) reply_[l].push_back(r);
  if (reply_[l].size() > before && !reply_pending_[l]) {
    ++stats_.roboclaw_requests;
    reply_pending_[l] = true;
    // The unit answers once the request's last byte is off the wire.
    const uint64_t when = line_tx_end_[l] - avr_->cycle;
    avr_cycle_timer_register(avr_, when ? when : 1, reply_timer, reply_ctx_[l]);
  }
}

void AvrSim::deliver_replies(int line) {
  const size_t l = static_cast<size_t>(line);
  reply_pending_[l] = false;
  std::deque<uint8_t>& q = uart_fifo_[l + 1];
  bus_bytes_cur_[l] += static_cast<uint32_t>(reply_[l].size());
  q.insert(q.end(), reply_[l].begin(), reply_[l].end());
  reply_[l].clear();
  feed_uart(line + 1);
}

void AvrSim::on_cs_pin(int pin, bool high) {
  if (!high) {
    cs_low_ = pin;
    dev_.spi_select(static_cast<uint8_t>(pin));
  } else if (cs_low_ == pin) {
    cs_low_ = -1;
    dev_.spi_deselect();
  }
}

void AvrSim::on_magnet_pin() {
  dev_.set_magnets(static_cast<uint8_t>(avr_->data[kPortA] & 0x7F));
}

void AvrSim::on_spi_out(uint8_t b) {
  ++stats_.spi_bytes;
  if (in_loop_) ++spi_bytes_cur_;
  const uint8_t reply = dev_.spi_exchange(b);  // 0xFF when nobody is selected (MISO pulled up)
  avr_raise_irq(avr_io_getirq(avr_, AVR_IOCTL_SPI_GETIRQ(0), SPI_IRQ_INPUT), reply);
}

void AvrSim::on_gpior0(uint8_t v) {
  const uint64_t c = avr_->cycle;
  switch (v) {
    case 0x01:
      if (first_tick_seen_) {
        for (size_t l = 0; l < 2; ++l) stats_.bus_bytes_per_tick[l].push_back(bus_bytes_cur_[l]);
        stats_.spi_bytes_per_tick.push_back(spi_bytes_cur_);
        stats_.isr_cycles_per_tick.push_back(isr_cycles_cur_);
        stats_.isr_count_per_tick.push_back(isr_count_cur_);
      }
      isr_cycles_cur_ = 0;
      isr_count_cur_ = 0;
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
    case 0x21:
      link_begin_ = c;
      in_link_ = true;
      break;
    case 0x22:
      if (in_link_) stats_.link_cycles.push_back(c - link_begin_);
      in_link_ = false;
      break;
    case 0x91:
      bus_poll_begin_ = c;
      in_bus_poll_ = true;
      break;
    case 0x92:
      if (in_bus_poll_) stats_.bus_poll_cycles.push_back(c - bus_poll_begin_);
      in_bus_poll_ = false;
      break;
    case 0x31:
    case 0x41:
    case 0x51:
    case 0x81: {
      const int r = v == 0x81 ? 3 : (v >> 4) - 3;
      region_begin_[r] = c;
      in_region_[r] = true;
      break;
    }
    case 0x32:
    case 0x42:
    case 0x52:
    case 0x82: {
      const int r = v == 0x82 ? 3 : (v >> 4) - 3;
      std::vector<uint64_t>* out[4] = {&stats_.encoder_cycles, &stats_.output_cycles,
                                       &stats_.telemetry_cycles, &stats_.residual_cycles};
      if (in_region_[r]) out[r]->push_back(c - region_begin_[r]);
      in_region_[r] = false;
      break;
    }
    case 0x61:
      isr_begin_ = c;
      in_isr_ = true;
      break;
    case 0x62:
      if (in_isr_) {
        isr_cycles_cur_ += c - isr_begin_;
        ++isr_count_cur_;
        if (!in_loop_ && !in_link_ && !in_bus_poll_ && first_tick_seen_)
          stats_.isr_cycles_outside += c - isr_begin_;
      }
      in_isr_ = false;
      break;
    case 0x70:
    case 0x71:
    case 0x72:
    case 0x73:
    case 0x74:
    case 0x75:
      // The mode of the step that just ended (its cycles are the last entry).
      if (!stats_.core_cycles.empty())
        stats_.core_cycles_by_mode[v - 0x70].push_back(stats_.core_cycles.back());
      break;
    default:
      break;
  }
}

void AvrSim::force_switch_open(int k, bool open) {
  dev_.force_switch_open(k, open);
  drive_switch_pins();
}

void AvrSim::drive_switch_pins() {
  const uint8_t closed = dev_.switches_closed();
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
  using F = sim::RoboClawLine::Failure;
  dev_.set_roboclaw_failure(module, f == RoboClawFailure::Silent
                                        ? F::Silent
                                        : (f == RoboClawFailure::BadCrc ? F::BadCrc : F::None));
}

void AvrSim::physics_step() {
  dev_.step(static_cast<double>(kPhysicsCycles) / frequency());
  drive_switch_pins();
  for (int n = 0; n < 3; ++n) feed_uart(n);
}

uint32_t AvrSim::stack_area_bytes() const {
  return stack_top_ - end_addr_ + 1;
}

uint32_t AvrSim::stack_high_water_bytes() const {
  uint32_t unused = 0;
  for (uint32_t a = end_addr_; a <= stack_top_ && avr_->data[a] == 0xC5; ++a) ++unused;
  return stack_area_bytes() - unused;
}

}  // namespace htetro::avrsim
