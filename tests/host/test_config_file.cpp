// The run-time config file (htetro_host/config_file.hpp): every row of the
// loader's table round-trips through `htetro config`'s TOML, bad files are
// one-line errors naming file:line:key, profiles are starting points.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "htetro/link/param_binding.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/config_file.hpp"

namespace {

using namespace htetro::host;
namespace hl = htetro::link;

/// Every row's value in c (seed exactly).
std::vector<double> values(const RunConfig& c) {
  std::vector<double> v;
  for (const ConfigKey& k : config_keys()) v.push_back(k.get(c));
  return v;
}

std::string printed(const RunConfig& c) {
  std::ostringstream s;
  print_config(s, c);
  return s.str();
}

void expect_same(const RunConfig& a, const RunConfig& b) {
  const std::vector<double> va = values(a), vb = values(b);
  ASSERT_EQ(va.size(), vb.size());
  for (size_t i = 0; i < va.size(); ++i) {
    EXPECT_EQ(va[i], vb[i]) << config_keys()[i].section << "." << config_keys()[i].key;
  }
  EXPECT_EQ(a.sim.seed, b.sim.seed);
  EXPECT_EQ(a.profile, b.profile);
}

std::string load_error(const std::string& text) {
  RunConfig c;
  std::string e;
  EXPECT_FALSE(load_config_text(text, "run.toml", "default", &c, &e)) << text;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  return e;
}

TEST(ConfigFile, RowsAreUniqueAndCoverEveryWritableRobotParameter) {
  std::set<std::string> seen;
  for (const ConfigKey& k : config_keys()) {
    EXPECT_TRUE(seen.insert(k.section + "." + k.key).second) << k.key;
    EXPECT_LE(k.min, k.max) << k.key;
    EXPECT_FALSE(k.doc.empty()) << k.key;
  }
  for (uint8_t id = 0; id < hl::kParamIdLimit; ++id) {
    float v = 0.0f;
    hl::ParamInfo info{};
    if (!hl::param_info(id, &info) || !hl::read_robot_param(htetro::RobotParams<double>(), id, &v)) continue;
    EXPECT_EQ(seen.count(std::string("robot.") + hl::param_name(id)), info.writable ? 1u : 0u)
        << hl::param_name(id);
  }
  EXPECT_TRUE(seen.count("sim.motor.time_constant"));
  EXPECT_TRUE(seen.count("tracker.pose_filter_gain"));
  EXPECT_TRUE(seen.count("robot.flip_hysteresis"));
}

TEST(ConfigFile, TheDefaultsArePrintedAndLoadBackUnchanged) {
  for (const char* profile : {"default", "ideal"}) {
    RunConfig c;
    ASSERT_TRUE(config_for_profile(profile, &c));
    RunConfig back;
    std::string e;
    ASSERT_TRUE(load_config_text(printed(c), "printed.toml", "default", &back, &e)) << e;
    expect_same(c, back);
  }
  // The printed defaults are the structs' own defaults.
  RunConfig c;
  ASSERT_TRUE(config_for_profile("default", &c));
  EXPECT_EQ(c.robot.steer_kp, htetro::RobotParams<double>().steer_kp);
  EXPECT_EQ(c.tracker.speed_max, TrackerConfig().speed_max);
  EXPECT_EQ(c.sim.motor.time_constant, SimConfig::disturbed().motor.time_constant);
}

TEST(ConfigFile, EveryFieldRoundTripsWithNonDefaultValues) {
  RunConfig c;
  ASSERT_TRUE(config_for_profile("default", &c));
  const std::vector<double> before = values(c);
  size_t i = 0;
  for (const ConfigKey& k : config_keys()) {
    double v = k.min + 0.3 * (k.max - k.min) + 1e-3 * static_cast<double>(i);  // distinct, awkward decimals
    if (k.type == ConfigType::Integer) {
      v = std::floor(std::min(v, 1e15));
      // A small range (0/1 selectors) can floor onto the default: step off it.
      if (v == before[i]) v = v + 1.0 <= k.max ? v + 1.0 : v - 1.0;
    }
    if (k.type == ConfigType::Bool) v = before[i] != 0.0 ? 0.0 : 1.0;
    if (v > k.max) v = k.max;
    k.set(c, v);
    ++i;
  }
  c.sim.seed = 12345678901234567ull;  // past 2^53: must stay exact
  const std::string text = printed(c);
  RunConfig back;
  std::string e;
  ASSERT_TRUE(load_config_text(text, "printed.toml", "default", &back, &e)) << e;
  expect_same(c, back);
  // And every value really changed (the test would pass on an ignored key otherwise).
  const std::vector<double> after = values(back);
  for (size_t j = 0; j < after.size(); ++j) {
    EXPECT_NE(after[j], before[j]) << config_keys()[j].key;
  }
}

TEST(ConfigFile, TheProfileIsTheStartingPointTheKeysOverride) {
  RunConfig c;
  std::string e;
  ASSERT_TRUE(
      load_config_text("profile = \"ideal\"\n[sim.pose]\nlatency = 0.02\n", "p.toml", "default", &c, &e))
      << e;
  EXPECT_EQ(c.profile, "ideal");
  EXPECT_EQ(c.sim.pose.latency, 0.02);
  EXPECT_EQ(c.sim.encoder.noise_sigma, 0.0);  // from the ideal profile
  EXPECT_EQ(c.sim.motor.time_constant, 0.0);
  // Without a profile line: the caller's base profile.
  ASSERT_TRUE(load_config_text("[robot]\nsteer_kp = 7\n", "p.toml", "ideal", &c, &e)) << e;
  EXPECT_EQ(c.profile, "ideal");
  EXPECT_EQ(c.robot.steer_kp, 7.0);
  ASSERT_TRUE(load_config_text("", "p.toml", "default", &c, &e)) << e;
  EXPECT_EQ(c.sim.encoder.noise_sigma, SimConfig::disturbed().encoder.noise_sigma);
}

TEST(ConfigFile, BadFilesAreOneLineErrorsNamingFileLineAndKey) {
  EXPECT_EQ(load_error("[sim.motor]\n\ntime_constnt = 0.1\n"),
            "run.toml:3: sim.motor.time_constnt: unknown key (htetro config lists them)");
  EXPECT_EQ(load_error("[sim.motor]\ntime_constant = \"fast\"\n"),
            "run.toml:2: sim.motor.time_constant: needs a number");
  EXPECT_EQ(load_error("[sim.encoder]\nbits = 12.5\n"), "run.toml:2: sim.encoder.bits: needs an integer");
  EXPECT_EQ(load_error("[tracker]\npredict_latency = 1\n"),
            "run.toml:2: tracker.predict_latency: needs true or false");
  EXPECT_EQ(load_error("[robot]\nsteer_kp = 80.0\n"),
            "run.toml:2: robot.steer_kp: 80.0 is outside [0.0, 50.0] 1/s");
  EXPECT_EQ(load_error("[sim.motor]\nrate_max = nan\n"),
            "run.toml:2: sim.motor.rate_max: nan is outside [0.1, 100.0] rad/s");
  EXPECT_EQ(load_error("[robot]\nblock_side = 0.3\n"),
            "run.toml:2: robot.block_side: unknown key (htetro config lists them)");
  EXPECT_EQ(load_error("[sim.battery]\nsag = 1\n"), "run.toml:1: sim.battery: unknown section [sim.battery]");
  EXPECT_EQ(load_error("profile = \"hardwired\"\n"),
            "run.toml:1: profile: unknown profile 'hardwired' (default|ideal|hardware)");
  EXPECT_EQ(load_error("profile = 3\n"), "run.toml:1: profile: needs a string");
  const std::string e = load_error("[sim\nseed = 1\n");
  EXPECT_EQ(e.rfind("run.toml:1: not TOML: ", 0), 0u) << e;
}

TEST(ConfigFile, TheCommandsTakeConfigAndProfile) {
  const std::string path = testing::TempDir() + "/htetro_bad_config.toml";
  {
    std::ofstream f(path);
    f << "[sim]\nseed = -1\n";
  }
  std::ostringstream out, err;
  EXPECT_EQ(run_cli({"sim", "--quiet", "--config", path}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(), "htetro sim: " + path + ":2: sim.seed: -1 is outside [0, 9200000000000000000]\n");
  err.str("");
  EXPECT_EQ(run_cli({"experiment", "--config", path}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(),
            "htetro experiment: " + path + ":2: sim.seed: -1 is outside [0, 9200000000000000000]\n");
  err.str("");
  EXPECT_EQ(run_cli({"sim", "--profile", "hardwired"}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(), "htetro sim: --profile needs default|ideal|hardware\n");
  err.str("");
  EXPECT_EQ(run_cli({"sim", "--config", "/nonexistent/x.toml"}, out, err, false), kExitBadInput);
  EXPECT_EQ(err.str(), "htetro sim: /nonexistent/x.toml:0: cannot read the config file\n");
  // `htetro config` prints a file that loads back to the defaults.
  std::ostringstream cfg;
  ASSERT_EQ(run_cli({"config", "--profile", "ideal"}, cfg, err, false), kExitOk);
  EXPECT_NE(cfg.str().find(
                "# first-order lag of the velocity loop; 0 = instant [s], 0.0 .. 1.0\ntime_constant = 0.0\n"),
            std::string::npos)
      << cfg.str();
  RunConfig back, ideal;
  std::string e;
  ASSERT_TRUE(load_config_text(cfg.str(), "out.toml", "default", &back, &e)) << e;
  ASSERT_TRUE(config_for_profile("ideal", &ideal));
  expect_same(back, ideal);
}

TEST(ConfigFile, FusionStandardDeviationsAreKeysWithUnitRangeAndChecks) {
  std::ostringstream cfg, err;
  ASSERT_EQ(run_cli({"config"}, cfg, err, false), kExitOk);
  EXPECT_NE(cfg.str().find("\n[fusion]\n"), std::string::npos) << cfg.str();
  EXPECT_NE(cfg.str().find("# localiser position noise per axis [m], 1e-06 .. 10.0\npose_xy_std = 0.03\n"),
            std::string::npos)
      << cfg.str();
  EXPECT_NE(cfg.str().find("[rad/sqrt(m+rad)], 1e-06 .. 3.2\nodom_theta_std = 0.02\n"), std::string::npos);
  RunConfig c;
  std::string e;
  ASSERT_TRUE(load_config_text("[fusion]\npose_xy_std = 0.08\nodom_xy_std = 0.05\ngate_reset = 7\n", "f.toml",
                               "default", &c, &e))
      << e;
  EXPECT_EQ(c.fusion.pose_xy_std, 0.08);
  EXPECT_EQ(c.fusion.odom_xy_std, 0.05);
  EXPECT_EQ(c.fusion.gate_reset, 7);
  EXPECT_EQ(c.fusion.pose_theta_std, FusionConfig().pose_theta_std);
  EXPECT_EQ(load_error("[fusion]\npose_xy_std = 0.0\n"),
            "run.toml:2: fusion.pose_xy_std: 0.0 is outside [1e-06, 10.0] m");
  EXPECT_EQ(load_error("[fusion]\n\nodom_theta_std = -0.1\n"),
            "run.toml:3: fusion.odom_theta_std: -0.1 is outside [1e-06, 3.2] rad/sqrt(m+rad)");
  EXPECT_EQ(load_error("[fusion]\npose_std = 0.1\n"),
            "run.toml:2: fusion.pose_std: unknown key (htetro config lists them)");
  EXPECT_EQ(load_error("[fusion]\ngate_reset = 0\n"),
            "run.toml:2: fusion.gate_reset: 0 is outside [1, 1000]");
}

TEST(ConfigFile, TrackTakesTheFusionSectionAndTheCommandLineWins) {
  const std::string path = testing::TempDir() + "/htetro_fusion.toml";
  {
    std::ofstream f(path);
    f << "[fusion]\npose_xy_std = 0.07\npose_theta_std = 0.05\nodom_xy_std = 0.04\n[tracker]\nspeed_max = "
         "0.1\n";
  }
  FusionConfig f;
  f.pose_xy_std = 0.2;  // as if --pose-std 0.2,... was given
  std::ostringstream notes;
  std::string e;
  ASSERT_TRUE(apply_fusion_config(path, false, true, &f, "htetro track", notes, &e)) << e;
  EXPECT_EQ(f.odom_xy_std, 0.04);
  EXPECT_EQ(f.pose_xy_std, 0.2);
  EXPECT_EQ(f.pose_theta_std, FusionConfig().pose_theta_std);
  EXPECT_EQ(notes.str(),
            "htetro track: " + path + ": only [fusion] applies to track; ignored: tracker.speed_max\n");
  {
    std::ofstream bad(path);
    bad << "[fusion]\npose_xy_std = 11\n";
  }
  // Checked before the port is opened: exit 2 naming the file, line and key.
  std::ostringstream out, err;
  EXPECT_EQ(
      run_cli({"track", "--port", "/dev/htetro-no-such-port", "--config", path, "--quiet"}, out, err, false),
      kExitBadInput);
  EXPECT_EQ(err.str(), "htetro track: " + path + ":2: fusion.pose_xy_std: 11.0 is outside [1e-06, 10.0] m\n");
}

}  // namespace
