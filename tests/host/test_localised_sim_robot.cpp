// The estimator in the loop of the in-process simulator
// (htetro_host/localised_sim_robot.hpp): each pose source hands the tracker
// what it should, measured against the plant's true pose; the study
// (`htetro experiment --localisation`) writes its table.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "htetro_host/cli.hpp"
#include "htetro_host/localisation_study.hpp"
#include "htetro_host/localised_sim_robot.hpp"

namespace {

using namespace htetro::host;

struct Drive {
  double max_error = 0.0;  ///< largest |pose handed on - true pose| [m]
  int poses = 0;
};

/// Drives a twist for `seconds` in 1 ms polls; compares every pose handed
/// on with the plant's pose at that time.
Drive drive(LocalisedSimRobot& r, SimRobot& sim, const htetro::BodyTwist<double>& tw, double seconds) {
  Drive d;
  EXPECT_EQ(r.send_twist(tw), LinkStatus::Ok);
  for (int k = 0; k < static_cast<int>(seconds * 1000); ++k) {
    if (k % 100 == 0) r.send_twist(tw);
    EXPECT_EQ(r.wait_for(0.001), LinkStatus::Ok) << r.last_error();
    if (std::optional<PoseMeasurement> p = r.receive_pose()) {
      ++d.poses;
      d.max_error = std::max(d.max_error,
                             std::hypot(p->pose.x - sim.plant().pose().x, p->pose.y - sim.plant().pose().y));
    }
  }
  return d;
}

TEST(LocalisedSimRobot, OdometryFollowsTheTruePoseOnAnIdealRobot) {
  const htetro::RobotParams<double> params;
  SimConfig cfg = SimConfig::ideal();
  SimRobot sim(htetro::Shape::O, params, cfg, {});
  LocalisedSimRobot r(sim, PoseSource::Odometry, FusionConfig(), htetro::Shape::O, params, {});
  const Drive d = drive(r, sim, {0.15, 0.05, 0.2}, 3.0);
  EXPECT_GE(d.poses, 25);  // 10 Hz
  EXPECT_LT(d.max_error, 0.01);
  EXPECT_GT(std::hypot(sim.plant().pose().x, sim.plant().pose().y), 0.3);
  EXPECT_EQ(r.estimator(), nullptr);
}

TEST(LocalisedSimRobot, FusedStaysNearTheTruthWhereOdometryDrifts) {
  const htetro::RobotParams<double> params;
  SimConfig cfg = SimConfig::disturbed();
  cfg.pose = localisation_study_localiser();
  cfg.pose.jump_rate = 0.0;
  cfg.traction.factor[0] = 0.8;  // one module slips: the odometry drifts
  SimRobot sim_o(htetro::Shape::I, params, cfg, {}), sim_f(htetro::Shape::I, params, cfg, {});
  LocalisedSimRobot odo(sim_o, PoseSource::Odometry, FusionConfig(), htetro::Shape::I, params, {});
  LocalisedSimRobot fused(sim_f, PoseSource::Fused, FusionConfig(), htetro::Shape::I, params, {});
  const Drive a = drive(odo, sim_o, {0.15, 0.0, 0.15}, 6.0);
  const Drive b = drive(fused, sim_f, {0.15, 0.0, 0.15}, 6.0);
  ASSERT_NE(fused.estimator(), nullptr);
  EXPECT_GE(fused.estimator()->counts().accepted, 20);  // 5 Hz over 6 s
  EXPECT_GE(b.poses, 50);
  EXPECT_LT(b.max_error, 0.12);
  EXPECT_GT(a.max_error, b.max_error);
}

TEST(LocalisedSimRobot, LocaliserHandsOnTheSensorsPosesAtItsRate) {
  const htetro::RobotParams<double> params;
  SimConfig cfg = SimConfig::ideal();
  cfg.pose = localisation_study_localiser();
  cfg.pose.jump_rate = 0.0;
  SimRobot sim(htetro::Shape::T, params, cfg, {});
  LocalisedSimRobot r(sim, PoseSource::Localiser, FusionConfig(), htetro::Shape::T, params, {});
  const Drive d = drive(r, sim, {0.0, 0.1, 0.0}, 2.0);
  EXPECT_GE(d.poses, 9);
  EXPECT_LE(d.poses, 11);
  EXPECT_EQ(r.localiser_poses(), d.poses);
}

}  // namespace

namespace {

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string c;
    while (std::getline(s, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

TEST(LocalisationStudy, WritesTheTableAndFusionBeatsEitherSourceAlone) {
  const std::string dir = testing::TempDir() + "/htetro_localisation_study";
  std::ostringstream out, err;
  ASSERT_EQ(
      run_cli({"experiment", "--localisation", "--localisation-runs", "1", "--out", dir}, out, err, false),
      kExitOk)
      << err.str();
  std::ifstream md(dir + "/localisation.md");
  std::stringstream text;
  text << md.rdbuf();
  for (const char* row : {"| I |", "| L |", "| Z |", "| O |", "| T |", "| S |", "| J |", "| **all** |"}) {
    EXPECT_NE(text.str().find(row), std::string::npos) << row;
  }
  EXPECT_NE(text.str().find("5 Hz, 150 ms latency, noise 30 mm"), std::string::npos) << text.str();
  // shape,source,run,seed,completed,...,estimate_vs_truth_rms_m (9)
  const auto rows = csv_rows(dir + "/localisation.csv");
  ASSERT_EQ(rows.size(), 21u);
  std::map<std::string, std::map<std::string, double>> estimate;
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 14u);
    EXPECT_EQ(r[4], "1") << r[0] << " " << r[1] << " completed";
    estimate[r[0]][r[1]] = std::stod(r[9]);
  }
  for (const auto& [shape, e] : estimate) {
    EXPECT_LT(e.at("fused"), e.at("odometry")) << shape;
    EXPECT_LT(e.at("fused"), e.at("localiser")) << shape;
  }
}

TEST(LocalisationStudy, BadRunCountExits2) {
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"experiment", "--localisation", "--localisation-runs", "0"}, out, err, false),
            kExitBadInput);
  EXPECT_EQ(err.str(), "htetro experiment: --localisation-runs needs 1..100\n");
}

}  // namespace
