#include "htetro_host/transform_log.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {

namespace {
constexpr double kDeg = 180.0 / M_PI;
}

void TransformLog::add(const SimRobot& robot, const ModuleTelemetry& t) {
  add(robot.plant(), robot.now(), t);
}

void TransformLog::add(const Plant& p, double now, const ModuleTelemetry& t) {
  Row r;
  r.t = now;
  for (int k = 0; k < 3; ++k) r.hinge_deg[static_cast<size_t>(k)] = p.hinge(k) * kDeg;
  r.estimate_deg = t.hinge_estimate() * kDeg;
  r.move_hinge = t.frame.move_hinge();
  r.move_phase = t.frame.move_phase();
  r.switches = t.frame.switches;
  r.magnets = t.frame.magnets;
  for (int i = 0; i < 4; ++i) {
    const Pose2 b = p.block_pose(i);
    const size_t u = static_cast<size_t>(i);
    r.x[u] = b.x;
    r.y[u] = b.y;
    r.theta_deg[u] = b.theta * kDeg;
  }
  rows_.push_back(r);
}

std::string TransformLog::header() {
  std::string h = "t,h1,h2,h3,estimate,move_hinge,phase,switches,magnets";
  for (int i = 1; i <= 4; ++i) {
    const std::string n = std::to_string(i);
    h += ",x" + n + ",y" + n + ",theta" + n;
  }
  return h;
}

bool TransformLog::write_csv(const std::string& path) const {
  std::ofstream f(path);
  if (!f) return false;
  f << header() << '\n';
  char b[512];
  for (const Row& r : rows_) {
    int n = std::snprintf(b, sizeof b, "%.4f,%.3f,%.3f,%.3f,%.3f,%u,%u,%u,%u", r.t, r.hinge_deg[0],
                          r.hinge_deg[1], r.hinge_deg[2], r.estimate_deg, r.move_hinge, r.move_phase,
                          r.switches, r.magnets);
    for (size_t i = 0; i < 4; ++i) {
      n += std::snprintf(b + n, sizeof b - static_cast<size_t>(n), ",%.5f,%.5f,%.3f", r.x[i], r.y[i],
                         r.theta_deg[i]);
    }
    f << b << '\n';
  }
  return static_cast<bool>(f);
}

}  // namespace htetro::host
