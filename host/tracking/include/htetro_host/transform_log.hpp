// A time series of one shape transformation in the in-process simulator,
// for tools/plot_transform.py: one row per telemetry frame the transformer
// sees, holding the plant's truth (hinge angles, block poses) next to what
// the firmware reports (hinge estimate, switches, magnets, move phase).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "htetro_host/robot_interface.hpp"

namespace htetro::host {

class SimRobot;
class Plant;

class TransformLog {
 public:
  struct Row {
    double t = 0.0;                     ///< robot time [s]
    std::array<double, 3> hinge_deg{};  ///< true hinge angles h1..h3 [deg]
    double estimate_deg = 0.0;          ///< the firmware's estimate of the moving hinge [deg]
    uint8_t move_hinge = 0;             ///< the moving hinge, 0..2
    uint8_t move_phase = 0;             ///< fw::MovePhase (0 idle .. 4 done, 5 failed)
    uint8_t switches = 0;               ///< bit k: switch set k closed (telemetry)
    uint8_t magnets = 0;                ///< bit k: magnet set k energised (telemetry)
    std::array<double, 4> x{}, y{};     ///< true block centres [m], world
    std::array<double, 4> theta_deg{};  ///< true block headings [deg], world
  };

  /// Records the plant's state now and the frame t (call from a TelemetryObserver).
  void add(const SimRobot& robot, const ModuleTelemetry& t);
  /// The same from the plant and the robot time now [s].
  void add(const Plant& plant, double now, const ModuleTelemetry& t);
  const std::vector<Row>& rows() const { return rows_; }
  /// The CSV header line (no newline): t,h1,h2,h3,estimate,move_hinge,phase,
  /// switches,magnets,x1,y1,theta1,..,x4,y4,theta4 (units as in Row).
  static std::string header();
  /// Writes header() and one line per row; false when the file cannot be written.
  bool write_csv(const std::string& path) const;

 private:
  std::vector<Row> rows_;
};

}  // namespace htetro::host
