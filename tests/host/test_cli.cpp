#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "../support/tolerances.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/log_writer.hpp"

using namespace htetro::host;

namespace {

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "htetro_cli_" + name;
  std::ofstream(path) << text;
  return path;
}

struct CliResult {
  int code;
  std::string out, err;
};

CliResult cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err, false);
  return {code, out.str(), err.str()};
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const char* kShortCourse = "x,y,theta\n0,0.3,0\n0.2,0.3,0\n";

}  // namespace

struct BadFile {
  const char* name;
  const char* text;
  const char* expect;
};

class SimRejectsCourse : public ::testing::TestWithParam<BadFile> {};

TEST_P(SimRejectsCourse, ExitsTwoWithOneLineNamingFileAndLine) {
  const std::string path = temp_file(GetParam().name, GetParam().text);
  const CliResult r = cli({"sim", "--quiet", "--course", path});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(path + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(GetParam().expect), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Files, SimRejectsCourse,
    ::testing::Values(BadFile{"MissingHeader", "0,1.2,0\n", ":1: expected the header"},
                      BadFile{"NonNumeric", "x,y,theta\n0,1.2,zero\n", ":2: theta 'zero' is not a number"},
                      BadFile{"NaN", "x,y,theta\n# c\nNaN,1,0\n", ":3: x 'NaN' is not finite"},
                      BadFile{"Inf", "x,y,theta\n0,-inf,0\n", ":2: y '-inf' is not finite"},
                      BadFile{"NoWaypoints", "x,y,theta\n", ":1: no waypoints"},
                      BadFile{"Absurd", "x,y,theta\n0,5000,0\n", ":2: position"},
                      BadFile{"Binary", "\x01\x02\x03\n", ":1: expected the header"}),
    [](const ::testing::TestParamInfo<BadFile>& i) { return std::string(i.param.name); });

TEST(Cli, MissingCourseFileExitsTwo) {
  const CliResult r = cli({"sim", "--quiet", "--course", "/nonexistent/c.csv"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("/nonexistent/c.csv:0: cannot open"), std::string::npos);
}

TEST(Cli, BadOptionsExitTwo) {
  EXPECT_EQ(cli({"sim", "--shape", "X"}).code, kExitBadInput);
  EXPECT_EQ(cli({"sim", "--seed", "-3"}).code, kExitBadInput);
  EXPECT_EQ(cli({"sim", "--start", "0,0"}).code, kExitBadInput);
  EXPECT_EQ(cli({"sim", "--bogus"}).code, kExitBadInput);
  EXPECT_EQ(cli({"fly"}).code, kExitBadInput);
  EXPECT_EQ(cli({}).code, kExitBadInput);
}

TEST(Cli, TimeoutExitsOne) {
  const CliResult r = cli({"sim", "--quiet", "--timeout", "2"});
  EXPECT_EQ(r.code, kExitTimeout);
  EXPECT_NE(r.out.find("NOT completed"), std::string::npos);
}

TEST(Cli, LogHasTheRequiredColumnsAndOneRowPerTick) {
  const std::string course = temp_file("short.csv", kShortCourse);
  const std::string log = ::testing::TempDir() + "htetro_cli_log.csv";
  const CliResult r = cli({"sim", "--quiet", "--shape", "S", "--course", course, "--log", log});
  ASSERT_EQ(r.code, kExitOk) << r.err << r.out;
  std::ifstream f(log);
  std::string header;
  std::getline(f, header);
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const std::set<std::string> have(cols.begin(), cols.end());
  std::vector<std::string> need = {"t", "x", "y", "theta", "x_ref", "y_ref", "theta_ref", "waypoint"};
  for (int i = 1; i <= 4; ++i) {
    for (const char* f2 : {"beta%d", "beta%d_d", "v%d", "wl%d", "wr%d", "m%d_x", "m%d_y", "m%d_heading"}) {
      char b[32];
      std::snprintf(b, sizeof b, f2, i);
      need.push_back(b);
    }
  }
  for (size_t k = 0; k < 8; ++k) EXPECT_EQ(cols[k], need[k]);  // the leading columns in order
  for (const std::string& n : need) EXPECT_TRUE(have.count(n)) << "missing column " << n;
  EXPECT_EQ(cols, log_columns());
  size_t rows = 0;
  double t_prev = -1;
  for (std::string line; std::getline(f, line); ++rows) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), static_cast<long>(cols.size() - 1));
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t_prev >= 0) {
      EXPECT_NEAR(t - t_prev, 0.02, htetro_test::kDoubleAccumulated);  // one row per 50 Hz tick
    }
    t_prev = t;
  }
  EXPECT_GT(rows, 100u);
}

TEST(Cli, SameSeedSameRunOtherSeedOtherRun) {
  const std::string course = temp_file("seed.csv", kShortCourse);
  auto run = [&](const char* seed, const char* name) {
    const std::string log = ::testing::TempDir() + name;
    const CliResult r = cli({"sim", "--quiet", "--course", course, "--seed", seed, "--log", log});
    EXPECT_EQ(r.code, kExitOk);
    return std::make_pair(r.out, slurp(log));
  };
  const auto a = run("7", "htetro_seed_a.csv");
  const auto b = run("7", "htetro_seed_b.csv");
  const auto c = run("8", "htetro_seed_c.csv");
  EXPECT_EQ(a.first.substr(0, a.first.find("sim/wall")), b.first.substr(0, b.first.find("sim/wall")));
  EXPECT_EQ(a.second, b.second);
  EXPECT_GT(a.second.size(), 1000u);
  EXPECT_NE(a.second, c.second);
}

// ---- input limits, log errors, strict numbers, port errors (issue 11) ----

TEST(CliCourseLimits, NonRegularFilesAreRefusedWithoutReading) {
  for (const char* dev : {"/dev/zero", "/dev/null", "/tmp"}) {
    const CliResult r = cli({"sim", "--quiet", "--course", dev});
    EXPECT_EQ(r.code, kExitBadInput) << dev;
    EXPECT_EQ(r.err, std::string("htetro sim: ") + dev + ":0: not a regular file\n");
  }
}

TEST(CliCourseLimits, OversizedFilesAndLongLinesAreRefused) {
  const std::string big = temp_file("big.csv", "x,y,theta\n" + std::string(2u << 20, '#') + "\n");
  CliResult r = cli({"sim", "--quiet", "--course", big});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(":0: larger than 1048576 bytes"), std::string::npos) << r.err.substr(0, 200);
  EXPECT_LT(r.err.size(), 400u);
  const std::string long_line = temp_file("long.csv", "x,y,theta\n0,1," + std::string(1000, '7') + "\n");
  r = cli({"sim", "--quiet", "--course", long_line});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find(":2: line longer than 256 characters"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 400u);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(CliCourseLimits, EscapeCodesInTheFileAreQuotedInTheMessage) {
  const std::string path = temp_file("esc.csv", "x,y,theta\n0,1,\x1b[2J\x1b]0;pwned\x07\n");
  const CliResult r = cli({"sim", "--quiet", "--course", path});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x07'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("theta '\\x1b[2J\\x1b]0;pwned\\x07' is not a number"), std::string::npos) << r.err;
}

TEST(CliLog, WriteErrorsExitNonZeroWithOneLine) {
  const std::string course = temp_file("full.csv", kShortCourse);
  const CliResult r = cli({"sim", "--quiet", "--course", course, "--log", "/dev/full"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "htetro sim: /dev/full: write error: No space left on device\n");
}

TEST(CliLog, TrackLeavesAnExistingLogAloneWhenItCannotConnect) {
  const std::string log = temp_file("keep.csv", "precious\n");
  const CliResult r = cli({"track", "--port", "/dev/htetro-no-such-port", "--quiet", "--log", log});
  EXPECT_EQ(r.code, kExitLinkError);
  EXPECT_EQ(slurp(log), "precious\n");
}

TEST(CliPlot, AFailedPlotExitsNonZeroAndKeepsItsData) {
  const std::string course = temp_file("plot.csv", kShortCourse);
  const std::string png = ::testing::TempDir() + "htetro_cli_failed_plot.png";
  std::remove((png + ".csv").c_str());
  ::setenv("HTETRO_TOOLS_DIR", "/nonexistent-htetro-tools", 1);
  const CliResult r = cli({"sim", "--quiet", "--course", course, "--plot", png});
  ::unsetenv("HTETRO_TOOLS_DIR");
  EXPECT_EQ(r.code, kExitToolFailed);
  EXPECT_NE(r.err.find("plot failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run data kept in " + png + ".csv"), std::string::npos) << r.err;
  EXPECT_GT(slurp(png + ".csv").size(), 1000u);
  std::remove((png + ".csv").c_str());
}

TEST(CliNumbers, LenientNumbersAreRefused) {
  for (const char* t : {"5x", "0x10", "inf", "nan", " 5", "", "1e400"}) {
    EXPECT_EQ(cli({"sim", "--quiet", "--timeout", t}).code, kExitBadInput) << t;
    EXPECT_EQ(cli({"track", "--port", "/dev/null", "--timeout", t}).code, kExitBadInput) << t;
  }
  for (const char* s : {"0x10", "7x", "+3", " 1"})
    EXPECT_EQ(cli({"sim", "--quiet", "--seed", s}).code, kExitBadInput) << s;
  for (const char* p : {"udp:80abc", "udp:0x50", "udp:", "udp:70000"}) {
    EXPECT_EQ(cli({"track", "--port", "/dev/null", "--pose", p}).code, kExitBadInput) << p;
  }
  EXPECT_EQ(cli({"track", "--port", "/dev/null", "--pose-timeout", "0.3s"}).code, kExitBadInput);
  EXPECT_EQ(cli({"monitor", "--port", "/dev/null", "--duration", "1abc"}).code, kExitBadInput);
  EXPECT_EQ(cli({"experiment", "--jobs", "2x"}).code, kExitBadInput);
}

TEST(CliPort, BadPortOptionsExitTwoWithTheRightWords) {
  CliResult r = cli({"track", "--port", "/dev/null", "--baud", "7"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("--baud '7' is not a supported rate"), std::string::npos) << r.err;
  r = cli({"track", "--quiet"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "htetro track: --port DEV is required\n");
  r = cli({"track", "--port", "/dev/null", "--quiet"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "htetro track: /dev/null is not a serial port\n");
  const std::string file = temp_file("notatty", "x");
  r = cli({"monitor", "--port", file});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "htetro monitor: " + file + " is not a serial port\n");
}
