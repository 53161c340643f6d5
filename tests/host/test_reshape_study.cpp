// `htetro experiment --reshape` in-process: the 42-row table under the
// default profile, the transformation log's columns and values, and the
// table's handling of a failed row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "htetro_host/cli.hpp"
#include "htetro_host/reshape_study.hpp"
#include "htetro_host/transform_log.hpp"

using namespace htetro::host;
using htetro::Shape;

namespace {

std::string temp_dir(const char* name) {
  const std::string d = (std::filesystem::temp_directory_path() / name).string();
  std::filesystem::remove_all(d);
  return d;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

}  // namespace

TEST(ReshapeStudy, DefaultProfileAllFortyTwoRowsOk) {
  ReshapeStudyOptions opt;
  opt.dir = temp_dir("htetro_reshape_study");
  opt.plots = false;
  std::ostringstream out, err;
  ASSERT_EQ(run_reshape_study(opt, out, err), kExitOk) << err.str();
  int rows = 0, ok = 0;
  bool summary = false;
  for (const std::string& l : lines_of(opt.dir + "/reshape.md")) {
    if (l.rfind("| ", 0) == 0 && l.find(" -> ") != std::string::npos &&
        l.find("from -> to") == std::string::npos) {
      ++rows;
      const bool row_ok = l.size() > 6 && l.compare(l.size() - 6, 6, "| ok |") == 0;
      ok += row_ok ? 1 : 0;
      EXPECT_TRUE(row_ok) << l;
    }
    summary = summary || l.rfind("42 of 42 transitions completed (all)", 0) == 0;
  }
  EXPECT_EQ(rows, 42);
  EXPECT_EQ(ok, 42);
  EXPECT_TRUE(summary);
  EXPECT_EQ(lines_of(opt.dir + "/reshape.csv").size(), 43u);  // header + 42
}

TEST(ReshapeStudy, RowFiguresComeFromThePlant) {
  const ReshapeRow r = run_reshape(Shape::I, Shape::T, RunConfig{});
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.steps, 3);
  EXPECT_EQ(r.steps_done, 3);
  EXPECT_EQ(r.swept_deg, 360.0);
  EXPECT_GT(r.seconds, 1.0);
  EXPECT_GT(r.wheel_rate_peak, 0.1);  // the wheels turned the blocks
  EXPECT_LE(r.drift_m, 0.01);         // issue 9: block 2 moves <= 1 cm
  EXPECT_LE(r.turn_rad, M_PI / 180.0);
  EXPECT_EQ(r.collisions, 0u);
}

TEST(ReshapeStudy, TransformLogHasTheColumnsAndFollowsTheMove) {
  TransformLog log;
  const ReshapeRow r = run_reshape(Shape::O, Shape::I, RunConfig{}, &log);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_GT(log.rows().size(), 50u);
  // O is (0, 180, 0); I is (0, 0, 0): hinge 2 turns 180 -> 0.
  EXPECT_NEAR(log.rows().front().hinge_deg[1], 180.0, 3.0);
  EXPECT_NEAR(log.rows().back().hinge_deg[1], 0.0, 3.0);
  const uint8_t target = htetro::lock_mask(htetro::hinge_angles_deg(Shape::I));
  EXPECT_EQ(log.rows().back().switches & target, target);
  EXPECT_EQ(log.rows().back().magnets & target, target);
  bool turning = false;
  for (const TransformLog::Row& row : log.rows())
    turning = turning || (row.move_phase == 2 && row.move_hinge == 1);
  EXPECT_TRUE(turning);

  const std::string path = temp_dir("htetro_transform_log.csv");
  ASSERT_TRUE(log.write_csv(path));
  const std::vector<std::string> lines = lines_of(path);
  ASSERT_EQ(lines.size(), log.rows().size() + 1);
  EXPECT_EQ(lines[0],
            "t,h1,h2,h3,estimate,move_hinge,phase,switches,magnets,x1,y1,theta1,x2,y2,theta2,x3,y3,theta3,x4,"
            "y4,theta4");
  for (size_t k = 1; k < lines.size(); k += 97) {
    EXPECT_EQ(std::count(lines[k].begin(), lines[k].end(), ','), 20) << lines[k];
  }
  EXPECT_FALSE(log.write_csv("/nonexistent-dir/x.csv"));
}

TEST(ReshapeStudy, FailedRowShowsItsErrorLineAndTheSummaryCountsIt) {
  ReshapeRow good, bad;
  good.ok = true;
  bad.from = Shape::I;
  bad.to = Shape::O;
  bad.error = "step 1/1: hinge 2 stalled | switch 4";
  std::ostringstream f;
  write_reshape_table(f, {good, bad});
  EXPECT_NE(f.str().find("| I -> O |"), std::string::npos);
  EXPECT_NE(f.str().find("| step 1/1: hinge 2 stalled / switch 4 |"), std::string::npos) << f.str();
  EXPECT_NE(f.str().find("\n1 of 2 transitions completed; "), std::string::npos) << f.str();
}

TEST(ReshapeStudy, UnwritableFolderIsBadInput) {
  ReshapeStudyOptions opt;
  opt.dir = "/proc/htetro-no-such/dir";
  opt.plots = false;
  std::ostringstream out, err;
  EXPECT_EQ(run_reshape_study(opt, out, err), kExitBadInput);
  EXPECT_NE(err.str().find("cannot create"), std::string::npos) << err.str();
}
