// The real ATmega2560 firmware (.elf) under simavr, its devices the shared
// plant-coupled device layer (htetro_sim/plant_devices.hpp, issue 5) that
// htetro-fw-sim uses too; this file only glues them to simavr's IRQs
// (docs/avr_sim.md):
//
//   USART0   host link: bytes to/from the caller (pty or in-process pipe),
//            fed at the UART's pace with XON/XOFF from simavr's 64-byte FIFO;
//   USART1/2 RoboClaw lines 0/1 (PlantDevices::roboclaw_rx / roboclaw_tx);
//            a reply enters the AVR's UART once the request's last byte is
//            off the wire (10 bit times after the TX byte);
//   SPI      PlantDevices' AMT20x: chip selects PL0..PL3 (IOPORT IRQs) ->
//            spi_select / spi_deselect, each SPI_IRQ_OUTPUT byte ->
//            spi_exchange -> SPI_IRQ_INPUT;
//   PORTA    hinge magnets -> set_magnets; PORTC limit switches (closed =
//            low) driven from switches_closed();
//   plant    PlantDevices::step(1 ms) from a cycle timer;
//   GPIOR0   probe markers (0x01/0x02 tick, 0x11/0x12 core, 0x21/0x22 link)
//            with cycle stamps;
//   SRAM     the painted stack is scanned from the harness (stack high water).
//
// Single-threaded: the caller advances simulated time with run_for_us();
// every device model runs from simavr callbacks and cycle timers.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "htetro/htetro.hpp"
#include "htetro_sim/plant.hpp"
#include "htetro_sim/plant_devices.hpp"
#include "htetro_sim/sim_config.hpp"

struct avr_t;

namespace htetro::avrsim {

enum class RoboClawFailure : uint8_t { None, Silent, BadCrc };

struct Options {
  std::string elf;
  htetro::Shape shape = htetro::Shape::O;
  htetro::host::SimConfig sim = htetro::host::SimConfig::disturbed();
  htetro::host::Pose2 start;
  bool preload_calibration = true;   ///< write a valid identity calibration image to the EEPROM
  bool close_shape_switches = true;  ///< the switches of `shape` are closed (hinges in place)
};

/// Figures collected while the firmware runs.
struct Stats {
  std::vector<uint64_t> loop_cycles;  ///< 0x01 -> 0x02
  std::vector<uint64_t> core_cycles;  ///< 0x11 -> 0x12
  std::vector<uint64_t> link_cycles;  ///< 0x21 -> 0x22 (LinkServer::poll, every main-loop pass)
  /// Core cycles by the TransientMode the step ran (0x70 + mode after 0x12):
  /// Idle, Parallel, LambdaTan, LambdaCot, Proportional, IcrPath.
  std::array<std::vector<uint64_t>, 6> core_cycles_by_mode;
  std::vector<uint64_t> encoder_cycles;    ///< 0x31 -> 0x32 (reads + calibration)
  std::vector<uint64_t> output_cycles;     ///< 0x41 -> 0x42 (supervisor + RoboClaw requests)
  std::vector<uint64_t> telemetry_cycles;  ///< 0x51 -> 0x52 (one telemetry frame)
  std::vector<uint64_t> residual_cycles;   ///< 0x81 -> 0x82 (non-concurrency measurement)
  /// 0x91 -> 0x92: Firmware::poll's MotorBus::poll outside the tick, every
  /// main-loop pass (RoboClaw replies and the request queue between ticks).
  std::vector<uint64_t> bus_poll_cycles;
  std::vector<uint64_t> isr_cycles_per_tick;  ///< sum of 0x61 -> 0x62 bodies between two 0x01
  std::vector<uint32_t> isr_count_per_tick;
  /// ISR bodies outside the tick (0x01..0x02), LinkServer::poll (0x21..0x22)
  /// and the bus poll (0x91..0x92) markers: the background work (the encoder sampler's SPI bytes) no
  /// other load figure holds.
  uint64_t isr_cycles_outside = 0;
  std::vector<uint64_t> tick_starts;  ///< cycle of each 0x01
  /// RoboClaw bytes on the wire (both directions) per tick, per line
  /// (between consecutive 0x01 markers).
  std::array<std::vector<uint32_t>, 2> bus_bytes_per_tick;
  /// SPI bytes clocked inside the tick markers (a blocking read waits for
  /// each; the interrupt-driven sampler clocks its bytes between ticks).
  std::vector<uint32_t> spi_bytes_per_tick;
  uint64_t spi_bytes = 0;
  uint64_t host_bytes_in = 0, host_bytes_out = 0;
  uint64_t roboclaw_requests = 0;
};

class AvrSim {
 public:
  explicit AvrSim(Options options);
  ~AvrSim();
  AvrSim(const AvrSim&) = delete;
  AvrSim& operator=(const AvrSim&) = delete;

  /// Loads the ELF and boots the core; false with a message on failure.
  bool load(std::string* error);

  /// Runs the core for `us` microseconds of simulated time (at least one
  /// instruction). False when the core stopped (crash or done).
  bool run_for_us(uint64_t us);
  uint64_t cycle() const;
  double time_s() const;  ///< simulated time since boot [s]
  uint32_t frequency() const { return 16000000u; }

  // --- host link (USART0) ---
  /// Bytes toward the firmware (queued, fed at the UART's pace).
  void host_write(const uint8_t* data, size_t n);
  /// Called with every byte the firmware transmits on USART0.
  std::function<void(uint8_t)> on_host_byte;
  size_t host_rx_queued() const { return host_in_.size(); }

  // --- fault injection (PlantDevices' hooks) ---
  /// Forces switch k open (true) or back to the model (false).
  void force_switch_open(int k, bool open);
  void set_roboclaw_failure(int module, RoboClawFailure f);

  // --- observation ---
  const htetro::host::Plant& plant() const { return dev_.plant(); }
  const htetro::sim::PlantDevices& devices() const { return dev_; }
  /// Wheel commands the RoboClaws hold now [rad/s], module order, forward
  /// positive (as of the last 1 ms plant step).
  double wheel_command_left(int m) const { return dev_.plant().left(m).command(); }
  double wheel_command_right(int m) const { return dev_.plant().right(m).command(); }
  bool all_wheel_commands_zero() const { return dev_.max_wheel_command() == 0.0; }
  uint8_t magnets() const { return dev_.magnets(); }
  uint8_t switches_closed() const { return dev_.switches_closed(); }
  const Stats& stats() const { return stats_; }
  /// Called after every 0x02 marker (end of a control tick).
  std::function<void()> on_tick_end;
  uint32_t watchdog_resets() const { return resets_; }
  /// Cycle profile: when `path` is set (htetro-avr-sim reads HTETRO_AVR_PROFILE),
  /// the cycles of every instruction are summed per program address and
  /// region (tick 0x01..0x02 outside the core, core 0x11..0x12, link poll
  /// 0x21..0x22, bus poll 0x91..0x92, other) and written to
  /// `path` when the simulator is destroyed: lines "region byte_address cycles"
  /// (tools/avr_profile.py groups them by the ELF's symbols).
  void set_profile_path(std::string path) { profile_path_ = std::move(path); }

  // --- memory figures ---
  uint32_t static_ram_bytes() const { return data_size_ + bss_size_; }
  uint32_t flash_bytes() const { return flash_size_; }
  /// Painted bytes overwritten at the deepest stack use so far.
  uint32_t stack_high_water_bytes() const;
  /// Bytes between the end of .bss and the top of RAM (the painted area).
  uint32_t stack_area_bytes() const;

  // simavr callbacks (public for the C trampolines)
  void on_gpior0(uint8_t v);
  void on_uart_out(int n, uint8_t b);
  void on_uart_xon(int n, bool on);
  void on_spi_out(uint8_t b);
  void on_cs_pin(int pin, bool high);
  void on_magnet_pin();
  void physics_step();
  void feed_uart(int n);
  void deliver_replies(int line);

 private:
  void drive_switch_pins();
  double byte_time_s(int uart) const;

  Options opt_;
  avr_t* avr_ = nullptr;
  htetro::sim::PlantDevices dev_;

  // UART input queues: 0 host, 1/2 RoboClaw lines.
  std::deque<uint8_t> host_in_;
  std::array<std::deque<uint8_t>, 3> uart_fifo_;  ///< bytes waiting to enter simavr's FIFO
  std::array<bool, 3> xon_{{true, true, true}};
  std::array<uint64_t, 2> line_tx_end_{};  ///< cycle when the line's last TX byte is off the wire
  std::array<bool, 2> reply_pending_{};
  std::array<std::vector<uint8_t>, 2>
      reply_{};  ///< the units' answer, waiting for the request to leave the wire
  std::array<void*, 2> reply_ctx_{};

  int cs_low_ = -1;  ///< PL pin held low (selected AMT20x), -1 none
  std::array<int, 7> pin_level_{{-1, -1, -1, -1, -1, -1, -1}};  ///< level driven on PC0..PC6

  // probes
  uint64_t loop_begin_ = 0, core_begin_ = 0, link_begin_ = 0;
  uint64_t bus_poll_begin_ = 0;
  bool in_loop_ = false, in_core_ = false, in_link_ = false, in_bus_poll_ = false;
  uint64_t region_begin_[4] = {0, 0, 0, 0};  ///< encoders, outputs, telemetry, residual
  bool in_region_[4] = {false, false, false, false};
  uint64_t isr_begin_ = 0;
  bool in_isr_ = false;
  uint64_t isr_cycles_cur_ = 0;
  uint32_t isr_count_cur_ = 0;
  std::array<uint32_t, 2> bus_bytes_cur_{};
  uint32_t spi_bytes_cur_ = 0;
  bool first_tick_seen_ = false;
  Stats stats_;

  // ELF
  uint32_t data_size_ = 0, bss_size_ = 0, flash_size_ = 0;
  uint32_t end_addr_ = 0, stack_top_ = 0;
  uint32_t resets_ = 0;

  // profile (set_profile_path)
  std::string profile_path_;
  /// Cycles per word address: tick (outside the core), link, bus, other, core.
  std::array<std::vector<uint64_t>, 5> profile_;
  void write_profile() const;
};

}  // namespace htetro::avrsim
