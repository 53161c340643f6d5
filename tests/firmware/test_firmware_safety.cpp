// Safety: boot state, watchdogs, and every fault path stops the motors and
// reports.
#include <vector>

#include "firmware_fixture.hpp"
#include "hal/probe.hpp"

using namespace fwtest;

TEST_F(FirmwareTest, BootSetsTheRoboClawFailsafeStopsMotorsAndArmsTheWatchdog) {
  unit(0).speed_m1 = 555;
  fw.begin();
  tick();
  for (uint8_t m = 0; m < 4; ++m) {
    EXPECT_EQ(unit(m).serial_timeout, 3) << int(m);
    EXPECT_GE(unit(m).drive_commands, 1u);
  }
  EXPECT_TRUE(all_units_stopped());
  EXPECT_TRUE(sys.armed);
  EXPECT_EQ(magnets.mask, 0);
  EXPECT_EQ(fw.faults(), 0);
}

TEST_F(FirmwareTest, ClearFaultsResendsTheRoboClawFailsafe) {
  // Motors unpowered at boot: no unit answers, all go offline.
  for (uint8_t m = 0; m < 4; ++m) unit(m).failure = sim::RoboClawLine::Failure::Silent;
  fw.begin();
  ticks_n(12);  // the boot requests (3 tries each) have all failed
  ASSERT_TRUE(fw.faults() & link::fault::kMotorComms);
  // The operator powers the motors: the units come up without the failsafe.
  for (uint8_t m = 0; m < 4; ++m) {
    unit(m).failure = sim::RoboClawLine::Failure::None;
    unit(m).serial_timeout = -1;
  }
  tick();  // the requests in flight to the silent units finish (and fail)
  for (uint8_t m = 0; m < 4; ++m) ASSERT_EQ(unit(m).serial_timeout, -1) << int(m);
  fw.clear_faults();
  ticks_n(2);  // queued by the next tick, on the wire right after it
  for (uint8_t m = 0; m < 4; ++m) EXPECT_EQ(unit(m).serial_timeout, 3) << int(m);
  EXPECT_EQ(fw.faults(), 0);
}

TEST_F(FirmwareTest, FailsafeIsResentInTheHousekeepingRotation) {
  fw.begin();
  tick();
  for (uint8_t m = 0; m < 4; ++m) unit(m).serial_timeout = -1;  // e.g. a brown-out of the units
  ticks_n(50);                                                  // 1 s
  for (uint8_t m = 0; m < 4; ++m) EXPECT_EQ(unit(m).serial_timeout, 3) << int(m);
  EXPECT_EQ(fw.faults(), 0);
}

TEST_F(FirmwareTest, HardwareWatchdogIsKickedOncePerMainLoopPass) {
  fw.begin();
  const uint32_t before = sys.kicks;
  tick();  // 21 passes
  EXPECT_EQ(sys.kicks - before, 21u);
}

TEST_F(FirmwareTest, WatchdogResetIsReportedAndMotionRefusedUntilCleared) {
  sys.watchdog_reset = true;
  fw.begin();
  lock(Shape::I);
  EXPECT_TRUE(fw.faults() & link::fault::kWatchdogReset);
  EXPECT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::FaultLatched);
  EXPECT_EQ(fw.direct_drive(0, 1.0f, 1.0f), link::Error::FaultLatched);
  fw.clear_faults();
  EXPECT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::Ok);
}

TEST_F(FirmwareTest, CommandWatchdogStopsTheWheelsByTheTimeoutAndLatches) {
  start_moving();
  fw.set_twist({0.2f, 0.0f, 0.0f});  // the last command
  const uint32_t t_cmd = clock.now_us;
  tick();
  const float cruise = fw.output().left[0];
  ASSERT_GT(cruise, 0.0f);
  const uint32_t timeout_us = fw.config().safety.command_timeout_ms * 1000u;
  const uint32_t window_start_us = timeout_us - fw.config().safety.command_stop_window_ms * 1000u;
  float prev = cruise;
  uint32_t first_slower_us = 0, first_zero_us = 0;
  // Every tick up to the timeout (a tick fires at the end of tick()).
  while (clock.now_us + 20000u - t_cmd <= timeout_us) {
    tick();
    const uint32_t silent = clock.now_us - t_cmd;
    const float now = fw.output().left[0];
    EXPECT_LE(now, prev + 1e-6f) << "at " << silent << " us";  // never speeds up
    if (first_slower_us == 0 && now < cruise - 1e-4f) first_slower_us = silent;
    if (first_zero_us == 0 && all_zero(fw.output())) first_zero_us = silent;
    prev = now;
    EXPECT_FALSE(fw.faults() & link::fault::kWatchdog) << "at " << silent << " us";  // not before the timeout
  }
  // Full speed until the stop window opens, then a ramp (not a step) that
  // ends at zero before the timeout: the wheels are stopped by 250 ms.
  EXPECT_GE(first_slower_us, window_start_us);
  ASSERT_GT(first_zero_us, first_slower_us + 20000u);  // at least two ticks of ramp
  EXPECT_LE(first_zero_us, timeout_us);
  EXPECT_TRUE(all_units_stopped());
  tick();  // past the timeout: latched, held at zero
  EXPECT_TRUE(fw.faults() & link::fault::kWatchdog);
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_EQ(fw.mode(), link::RunMode::Idle);
  EXPECT_EQ(fw.set_twist({0.2f, 0.0f, 0.0f}), link::Error::FaultLatched);  // latched
  fw.clear_faults();
  EXPECT_EQ(fw.set_twist({0.2f, 0.0f, 0.0f}), link::Error::Ok);
}

TEST_F(FirmwareTest, ACommandInTheStopWindowResumesWithoutAFault) {
  start_moving();
  const float cruise = fw.output().left[0];
  ticks_n(9);  // 180 ms of silence: inside the stop window, slowing down
  ASSERT_LT(fw.output().left[0], cruise - 1e-4f);
  ASSERT_GT(fw.output().left[0], 0.0f);
  for (int i = 0; i < 40; ++i) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    tick();
  }
  EXPECT_EQ(fw.faults(), 0);
  EXPECT_NEAR(fw.output().left[0], cruise, 1e-3f);
}

TEST_F(FirmwareTest, ClearFaultsDuringTheWatchdogRampDoesNotRestartTheStaleTwist) {
  start_moving();
  fw.set_twist({0.2f, 0.0f, 0.0f});  // the last motion command
  const uint32_t t_cmd = clock.now_us;
  const uint32_t timeout_us = fw.config().safety.command_timeout_ms * 1000u;
  // Stop the wheels part of the way with the watchdog's stop window, then
  // clear faults every tick (never a motion command): the clears must not
  // restart the stale twist, and the wheels keep slowing, on the same stop
  // window ramp, to zero by the timeout after the last motion command.
  ticks_n(9);
  float prev = fw.output().left[0];
  ASSERT_GT(prev, 0.0f);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(fw.clear_faults(), link::Error::Ok);
    EXPECT_EQ(fw.mode(), link::RunMode::Idle);
    tick();
    const float now = fw.output().left[0];
    EXPECT_LE(now, prev) << "tick " << i;  // never back up
    if (clock.now_us - t_cmd + 40000u < timeout_us) {
      EXPECT_GT(now, 0.0f) << "tick " << i;  // a ramp, not a step
    }
    if (clock.now_us - t_cmd >= timeout_us) {
      EXPECT_EQ(now, 0.0f) << "tick " << i;  // zero by the timeout
    }
    prev = now;
  }
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_TRUE(all_units_stopped());
  EXPECT_EQ(fw.mode(), link::RunMode::Idle);
  // A real motion command still works afterwards.
  fw.clear_faults();
  EXPECT_EQ(fw.set_twist({0.2f, 0.0f, 0.0f}), link::Error::Ok);
}

// Regression (found by fw_fuzz): a ClearFaults while driving, before the
// stop window, ended the twist and left the wheels on the gentle Idle ramp
// (watchdog_ramp), outside the watchdog: they still turned 390 ms after the
// last motion command. The wheels must be at zero by the command timeout
// after the last motion command whatever the mode.
TEST_F(FirmwareTest, ClearFaultsWhileDrivingStillStopsTheWheelsByTheCommandTimeout) {
  start_moving();
  for (int i = 0; i < 10; ++i) {  // fast: the gentle ramp (30 rad/s^2) needs longer than the timeout
    fw.set_twist({0.6f, 0.0f, 0.0f});
    tick();
  }
  fw.set_twist({0.6f, 0.0f, 0.0f});  // the last motion command
  const uint32_t t_cmd = clock.now_us;
  const uint32_t timeout_us = fw.config().safety.command_timeout_ms * 1000u;
  ticks_n(3);  // 60 ms later, before the stop window
  ASSERT_GT(fw.output().left[0], 0.25f * fw.config().safety.watchdog_ramp);  // > 250 ms of gentle ramp
  EXPECT_EQ(fw.clear_faults(), link::Error::Ok);
  EXPECT_EQ(fw.mode(), link::RunMode::Idle);
  float prev = fw.output().left[0];
  while (clock.now_us - t_cmd < timeout_us + 40000u) {
    tick();
    const float now = fw.output().left[0];
    EXPECT_LE(now, prev);  // never back up
    prev = now;
    if (clock.now_us - t_cmd >= timeout_us) {
      EXPECT_TRUE(all_zero(fw.output())) << (clock.now_us - t_cmd) / 1000u << " ms after the last twist";
    }
  }
  EXPECT_TRUE(all_units_stopped());
  EXPECT_EQ(fw.faults(), 0);  // Idle: the expiry latches nothing (no motion was commanded)
}

TEST_F(FirmwareTest, ClearFaultsDoesNotFeedTheCommandWatchdog) {
  start_moving();
  for (int i = 0; i < 13; ++i) {  // 260 ms of clear_faults only, no motion command
    fw.clear_faults();
    tick();
  }
  EXPECT_EQ(fw.mode(), link::RunMode::Idle);  // the first clear already ended the motion
  ticks_n(60);
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_TRUE(all_units_stopped());
}

TEST_F(FirmwareTest, CommandsKeepTheWatchdogFed) {
  start_moving();
  for (int i = 0; i < 30; ++i) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    tick();
  }
  EXPECT_EQ(fw.faults(), 0);
}

TEST_F(FirmwareTest, MorphologyFaultStopsWithinOneTick) {
  start_moving();
  fw.set_twist({0.2f, 0.0f, 0.0f});
  switches.closed = static_cast<uint8_t>(switches.closed & ~0x20);  // block 4's switch opens
  tick();                                                           // debounce (5 ms) + the tick
  EXPECT_TRUE(fw.faults() & link::fault::kShapeMismatch);
  EXPECT_EQ(fw.lock().state(), LockState::Lost);
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_TRUE(all_units_stopped());
  link::Telemetry t;
  fw.telemetry(&t);
  EXPECT_TRUE(t.faults & link::fault::kShapeMismatch);
  EXPECT_EQ(fw.set_twist({0.2f, 0.0f, 0.0f}), link::Error::FaultLatched);
}

TEST_F(FirmwareTest, SwitchOpeningShorterThanATickBetweenTicksIsAMorphologyFault) {
  start_moving();
  fw.set_twist({0.2f, 0.0f, 0.0f});
  const uint8_t required = fw.config().lock.shape[static_cast<uint8_t>(Shape::I)].switches;
  const uint8_t sw = static_cast<uint8_t>(required & -required);
  const uint8_t closed = switches.closed;
  ASSERT_TRUE(closed & sw);
  // One tick period: the switch opens 8 ms, entirely between two ticks.
  for (int i = 0; i < 20; ++i) {
    switches.closed = (i >= 4 && i < 12) ? static_cast<uint8_t>(closed & ~sw) : closed;
    clock.advance_us(1000);
    fw.poll();
  }
  ASSERT_EQ(switches.closed, closed);
  ticks.pending = 1;
  fw.poll();
  link::Telemetry t;
  fw.telemetry(&t);
  EXPECT_EQ(t.switches & sw, sw);  // closed again at the tick
  EXPECT_TRUE(fw.faults() & link::fault::kShapeMismatch);
  EXPECT_EQ(fw.lock().state(), LockState::Lost);
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_TRUE(all_units_stopped());
}

// On the AVR a main-loop pass lasts most of a tick (~20 ms): one switch
// sample per pass. The debounce is a window of time, so the opening is
// accepted at the second pass that sees it, not after debounce_ms passes
// (issue 11 item 11: ~100 ms with the pass-counting debouncer).
TEST_F(FirmwareTest, MorphologyStopWhenEveryPassLastsATick) {
  start_moving();
  const uint8_t required = fw.config().lock.shape[static_cast<uint8_t>(Shape::I)].switches;
  const uint8_t sw = static_cast<uint8_t>(required & -required);
  switches.closed = static_cast<uint8_t>(switches.closed & ~sw);
  int passes = 0;
  while (!(fw.faults() & link::fault::kShapeMismatch) && passes < 10) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    clock.advance_us(20000);
    ticks.pending = 1;
    fw.poll();  // one sample, one tick
    ++passes;
  }
  EXPECT_LE(passes, 2) << "morphology fault only after " << passes << " passes of 20 ms";
  EXPECT_TRUE(all_zero(fw.output()));
  EXPECT_TRUE(all_units_stopped());
}

TEST_F(FirmwareTest, EncoderFaultStopsAndReportsTheModule) {
  start_moving();
  encoder.status[2] = EncoderStatus::Timeout;
  fw.set_twist({0.2f, 0.0f, 0.0f});
  tick();
  EXPECT_TRUE(fw.faults() & link::fault::kEncoder);
  EXPECT_TRUE(all_units_stopped());
  Diagnostics t;
  fw.diagnostics(&t);
  EXPECT_EQ(t.encoder_fault_modules, 0x04);
}

// The tick's calibration is integer only (no float path): an encoder whose
// counts per turn is not a power of two reads as an encoder fault on every
// module (before, a float path converted it).
TEST_F(FirmwareTest, EncoderWhoseCountsPerTurnIsNotAPowerOfTwoIsAnEncoderFault) {
  encoder.cpt = 4000;
  fw.begin();
  tick();
  EXPECT_TRUE(fw.faults() & link::fault::kEncoder);
  Diagnostics t;
  fw.diagnostics(&t);
  EXPECT_EQ(t.encoder_fault_modules, 0x0F);
}

TEST_F(FirmwareTest, SilentRoboClawIsABusFaultAndTheOthersAreStopped) {
  start_moving();
  unit(1).failure = sim::RoboClawLine::Failure::Silent;
  for (int i = 0; i < 4; ++i) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    tick();
  }
  EXPECT_TRUE(fw.faults() & link::fault::kMotorComms);
  EXPECT_TRUE(all_zero(fw.output()));
  // Every unit, the silent one included (it still receives, it only does
  // not answer), has been told zero speeds.
  for (uint8_t m = 0; m < 4; ++m) {
    EXPECT_EQ(unit(m).speed_m1, 0) << int(m);
    EXPECT_EQ(unit(m).speed_m2, 0) << int(m);
  }
  Diagnostics t;
  fw.diagnostics(&t);
  EXPECT_TRUE(t.bus_fault_modules & 0x02);
  EXPECT_GE(t.bus_retries, 2);
}

TEST_F(FirmwareTest, OfflineUnitGetsOneZeroSpeedPacketPerTickAndNoReads) {
  start_moving();
  unit(1).failure = sim::RoboClawLine::Failure::Silent;
  ticks_n(4);
  ASSERT_TRUE(fw.faults() & link::fault::kMotorComms);
  const uint32_t drives = unit(1).drive_commands;
  const size_t tx = line0.tx.size();
  Diagnostics t0;
  fw.diagnostics(&t0);
  ticks_n(5);
  EXPECT_EQ(unit(1).drive_commands - drives, 5u);  // one try a tick, not three
  EXPECT_EQ(unit(1).speed_m1, 0);
  EXPECT_EQ(unit(1).speed_m2, 0);
  Diagnostics t1;
  fw.diagnostics(&t1);
  EXPECT_EQ(t1.bus_retries, t0.bus_retries);  // no retries to the offline unit
  // Line 0 per tick: unit 0's cmd 37 (12 B) + cmd 78 (2 B), unit 1's cmd 37
  // (12 B) only, plus 2-byte housekeeping reads and the failsafe rotation.
  EXPECT_LE(line0.tx.size() - tx, 5u * 26u + 5u * 2u + 5u);  // + at most one cmd 14 (5 B)
  EXPECT_GE(line0.tx.size() - tx, 5u * 26u);
}

TEST_F(FirmwareTest, BadCrcAndGarbageRepliesAreBusFaults) {
  for (auto f : {sim::RoboClawLine::Failure::BadCrc, sim::RoboClawLine::Failure::Garbage,
                 sim::RoboClawLine::Failure::Short}) {
    start_moving();
    unit(3).failure = f;
    for (int i = 0; i < 4; ++i) {
      fw.set_twist({0.2f, 0.0f, 0.0f});
      tick();
    }
    EXPECT_TRUE(fw.faults() & link::fault::kMotorComms) << int(f);
    EXPECT_TRUE(all_zero(fw.output()));
    for (uint8_t m = 0; m < 4; ++m) {  // the failing unit 3 included
      EXPECT_EQ(unit(m).speed_m1, 0) << int(f) << " unit " << int(m);
      EXPECT_EQ(unit(m).speed_m2, 0) << int(f) << " unit " << int(m);
    }
    unit(3).failure = sim::RoboClawLine::Failure::None;
    ticks_n(3);
    fw.clear_faults();
  }
}

TEST_F(FirmwareTest, RoboClawErrorFlagsStop) {
  start_moving();
  unit(0).status = 0x0002;  // e.g. M2 over-current on this firmware
  for (int i = 0; i < 12; ++i) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    tick();
  }
  EXPECT_TRUE(fw.faults() & link::fault::kMotorDriver);
  EXPECT_TRUE(all_units_stopped());
  Diagnostics t;
  fw.diagnostics(&t);
  EXPECT_EQ(t.driver_status[0], 2u);
}

TEST_F(FirmwareTest, CorruptCalibrationIsReportedAndClosedLoopRefused) {
  storage.bytes[kCalEepromAddress + 30] ^= 0x01;
  fw.begin();
  lock(Shape::I);
  EXPECT_TRUE(fw.faults() & link::fault::kCalibration);
  EXPECT_EQ(fw.set_twist({0.1f, 0.0f, 0.0f}), link::Error::FaultLatched);
  fw.clear_faults();
  tick();
  EXPECT_TRUE(fw.faults() & link::fault::kCalibration);        // still corrupt: latches again
  EXPECT_EQ(fw.direct_drive(0, 1.0f, 1.0f), link::Error::Ok);  // direct drive needs no calibration
}

TEST_F(FirmwareTest, MissedTicksAndLongTicksCountAsOverruns) {
  fw.begin();
  tick();
  ticks.pending = 3;
  fw.poll();
  link::Telemetry t;
  fw.telemetry(&t);
  EXPECT_EQ(t.overruns, 2);
  EXPECT_EQ(fw.tick_count(), 2u);
}

// The non-concurrency measurement waits for a tick with room: on ticks that
// have used more than kResidualSlackUs before it (here every clock read
// inside the tick takes 1 ms) it is postponed, and it runs on the first
// tick with room, then on its schedule again (one tick in ten).
TEST_F(FirmwareTest, NonConcurrencyMeasurementIsPostponedOnLongTicks) {
  static int measured;
  measured = 0;
  start_moving();
  g_probe_hook = [](uint8_t m) {
    if (m == kResidualBegin) ++measured;
  };
  const auto one_tick = [this](uint32_t step_us) {
    fw.set_twist({0.2f, 0.0f, 0.0f});
    for (int i = 0; i < 20; ++i) {
      clock.advance_us(1000);
      fw.poll();
    }
    ticks.pending = 1;
    clock.step_per_read = step_us;  // the tick's own reads
    fw.poll();
    clock.step_per_read = 0;
  };
  for (int k = 0; k < 3 * Firmware::kResidualEveryTicks; ++k) one_tick(1000);
  EXPECT_EQ(measured, 0) << "measured on a tick past its slack";
  EXPECT_EQ(fw.mode(), link::RunMode::Twist);  // the slow ticks kept driving
  one_tick(0);
  EXPECT_EQ(measured, 1) << "the postponed measurement runs on the first tick with room";
  for (int k = 0; k < Firmware::kResidualEveryTicks; ++k) one_tick(0);
  EXPECT_EQ(measured, 2) << "then one tick in ten";
  g_probe_hook = nullptr;
}

TEST_F(FirmwareTest, ProbeMarkersBracketTheLoopAndTheCore) {
  static std::vector<uint8_t> marks;
  marks.clear();
  g_probe_hook = [](uint8_t m) { marks.push_back(m); };
  start_moving();
  marks.clear();
  fw.set_twist({0.2f, 0.0f, 0.0f});
  tick();
  g_probe_hook = nullptr;
  // The main loop's bus polls (kBusPollBegin/End) come in pairs, all outside the tick.
  std::vector<uint8_t> bus_polls, tick_marks;
  bool in_tick = false;
  for (uint8_t m : marks) {
    if (m == kLoopBegin) in_tick = true;
    if (m == kLoopEnd) in_tick = false;
    if (m == kBusPollBegin || m == kBusPollEnd) {
      EXPECT_FALSE(in_tick) << "a bus-poll marker inside the tick";
      EXPECT_EQ(m, bus_polls.size() % 2 == 0 ? kBusPollBegin : kBusPollEnd);
      bus_polls.push_back(m);
    } else {
      tick_marks.push_back(m);
    }
  }
  EXPECT_GE(bus_polls.size(), 4u);  // before and after the tick at least
  EXPECT_EQ(bus_polls.size() % 2, 0u);
  marks = tick_marks;
  EXPECT_EQ(marks.size(), 9u);
  ASSERT_GE(marks.size(), 6u);
  const uint8_t mode_mark = marks[5];
  EXPECT_GE(mode_mark, kCoreMode);
  EXPECT_LE(mode_mark, kCoreMode + 4);
  EXPECT_EQ(marks, (std::vector<uint8_t>{kLoopBegin, kEncodersBegin, kEncodersEnd, kCoreBegin, kCoreEnd,
                                         mode_mark, kOutputsBegin, kOutputsEnd, kLoopEnd}));
}
