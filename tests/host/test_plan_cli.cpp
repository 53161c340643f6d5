// `htetro plan`: the transformation planner on the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "htetro_host/cli.hpp"

using namespace htetro::host;

namespace {

struct CliResult {
  int code;
  std::string out, err;
};

CliResult cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = run_cli(args, out, err, false);
  return {code, out.str(), err.str()};
}

int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(PlanCli, PrintsTheStepsMasksAndCostOfIToO) {
  const CliResult r = cli({"plan", "I", "O"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(r.err.empty());
  EXPECT_NE(r.out.find("plan I -> O: hinges (0, 0, 0) -> (0, 180, 0) deg"), std::string::npos) << r.out;
  // step 1, hinge 2, 0 -> 180, blocks 3,4, magnet 2 released, switch 4 confirms, sets 0 and 5 held.
  EXPECT_NE(
      r.out.find("1     2      0 -> 180          3,4            2                 4                 0,5\n"),
      std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("cost: 180 deg swept, 1 move\n"), std::string::npos) << r.out;
  EXPECT_EQ(lines(r.out), 4);
}

TEST(PlanCli, LowerCaseShapesAndSetOneConfirmsTsHinge1) {
  const CliResult r = cli({"plan", "s", "t"});
  EXPECT_EQ(r.code, kExitOk);
  // S -> T: hinge 1 from 0 to 90 deg releases set 0 and is confirmed by set 1.
  EXPECT_NE(r.out.find("0 -> 90           1              0                 1 "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("note: no EM/LS set latches"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cost: 90 deg swept, 1 move"), std::string::npos) << r.out;
}

TEST(PlanCli, TToJWithAndWithoutLatchedRests) {
  EXPECT_NE(cli({"plan", "T", "J"}).out.find("cost: 360 deg swept, 3 moves"), std::string::npos);
  EXPECT_NE(cli({"plan", "T", "J", "--unlatched-rests"}).out.find("cost: 360 deg swept, 3 moves"),
            std::string::npos);
}

TEST(PlanCli, BadInputIsOneLineAndExitTwo) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"plan", "X", "O"},
                                               {"plan", "I"},
                                               {"plan", "I", "OO"},
                                               {"plan", "I", "O", "--bogus"},
                                               {"plan", "I", "O", "--clearance", "abc"},
                                               {"plan", "--table", "I"}}) {
    const CliResult r = cli(args);
    EXPECT_EQ(r.code, kExitBadInput) << args.back();
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_NE(cli({"plan", "X", "O"}).err.find("unknown shape 'X'"), std::string::npos);
}

TEST(PlanCli, TableHasAllFortyTwoPlans) {
  const CliResult r = cli({"plan", "--table"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_EQ(lines(r.out), 2 + 7 + 2);
  EXPECT_NE(r.out.find("42 of 42 transitions planned, swept 90° to 450°"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("none:"), std::string::npos);
}
