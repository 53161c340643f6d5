// The real firmware (fw::Firmware) on the SITL board, with the robot's
// RoboClaw units wired differently from the firmware's bus configuration:
// the simulated units answer only at their own address, so a firmware that
// talks to a unit that is not there faults as it would on the robot.
//
// The firmware's unit addresses are not a run-time parameter (BusConfig has
// no ParamId), so the mismatch is made on the robot's side: the plant's unit
// table (PlantDevices::wire_units) puts module 2's unit at 0x84, while the
// firmware still addresses it at its default 0x82.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/firmware.hpp"
#include "htetro/link/vocabulary.hpp"
#include "htetro_sim/sitl_board.hpp"

namespace {

using htetro::Shape;
namespace fw = htetro::fw;
namespace sim = htetro::sim;

struct Outcome {
  uint16_t faults;
  double max_wheel_command;   ///< at the end [rad/s]
  double peak_wheel_command;  ///< over the run [rad/s]
};

// Boots the firmware, locks shape O and commands 0.2 m/s forward for `seconds`.
Outcome drive(const fw::BusConfig& wiring, double seconds) {
  sim::SitlBoard board(Shape::O, htetro::RobotParams<double>(), htetro::host::SimConfig::ideal(), {});
  board.devices().wire_units(wiring);
  fw::Firmware firmware(board.hal(), board.encoder());
  firmware.begin();
  firmware.set_active_shape(Shape::O);
  firmware.confirm_shape(Shape::O);
  Outcome o{0, 0.0, 0.0};
  double next_twist = 0.0;
  while (board.time() < seconds) {
    if (board.time() >= next_twist) {
      firmware.set_twist({0.2f, 0.0f, 0.0f});  // refused once faulted
      next_twist += 0.02;
    }
    board.advance(1e-3);
    for (int k = 0; k < 2; ++k) firmware.poll();
    o.peak_wheel_command = std::max(o.peak_wheel_command, board.devices().max_wheel_command());
  }
  o.faults = firmware.faults();
  o.max_wheel_command = board.devices().max_wheel_command();
  return o;
}

TEST(MiswiredRoboClaw, CorrectlyWiredRobotDrivesWithoutMotorBusFault) {
  const Outcome o = drive(fw::BusConfig{}, 1.0);
  EXPECT_EQ(o.faults & htetro::link::fault::kMotorComms, 0u);
  EXPECT_GT(o.max_wheel_command, 1.0) << "the robot drives";
}

TEST(MiswiredRoboClaw, WrongUnitAddressFaultsTheMotorBusAndStopsEveryWheel) {
  fw::BusConfig wiring;
  wiring.address[2] = 0x84;  // the firmware asks for 0x82 on line 1: nobody answers
  const Outcome o = drive(wiring, 1.0);
  EXPECT_NE(o.faults & htetro::link::fault::kMotorComms, 0u) << "faults 0x" << std::hex << o.faults;
  EXPECT_EQ(o.max_wheel_command, 0.0) << "all wheel commands zero";
  EXPECT_EQ(o.peak_wheel_command, 0.0) << "no wheel ever moved: the fault came before motion";
}

}  // namespace
