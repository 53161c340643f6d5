#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "../support/tolerances.hpp"
#include "htetro_host/course.hpp"

using namespace htetro::host;

namespace {
CourseResult parse(const std::string& text) {
  std::istringstream in(text);
  return parse_course(in, "c.csv");
}
}  // namespace

TEST(Course, ParsesCommentsBlankLinesAndDegrees) {
  const CourseResult r = parse("# a course\nx,y,theta\n\n0,1.2,0\n  # mid comment\n0.5, 1.2, 90\r\n");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.course.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(r.course.waypoints[1].x, 0.5);
  EXPECT_NEAR(r.course.waypoints[1].theta, M_PI / 2, htetro_test::kDoubleRoundoff);
}

TEST(Course, OptionalShapeColumnTransformsAtThatWaypoint) {
  const CourseResult r = parse("x,y,theta,shape\n0,1,0\n1,1,0,I\n2,1,0,o\n");
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.course.waypoints.size(), 3u);
  EXPECT_FALSE(r.course.waypoints[0].has_shape);
  EXPECT_TRUE(r.course.waypoints[1].has_shape);
  EXPECT_EQ(r.course.waypoints[1].shape, htetro::Shape::I);
  EXPECT_EQ(r.course.waypoints[2].shape, htetro::Shape::O);
  const CourseResult bad = parse("x,y,theta,shape\n0,1,0,Q\n");
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("c.csv:2: shape 'Q' is not one of I L Z O T S J"), std::string::npos) << bad.error;
}

TEST(Course, DefaultIsThePapers) {
  const Course c = default_course();
  ASSERT_EQ(c.waypoints.size(), 5u);
  EXPECT_DOUBLE_EQ(c.waypoints[2].x, 0.8);
  EXPECT_DOUBLE_EQ(c.waypoints[2].y, 2.5);
  EXPECT_DOUBLE_EQ(c.waypoints[4].y, 5.0);
}

struct BadCase {
  const char* name;
  const char* text;
  const char* expect;  // substring of the message, including FILE:LINE
};

class CourseRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(CourseRejects, WithFileLineAndProblem) {
  const CourseResult r = parse(GetParam().text);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find(GetParam().expect), std::string::npos) << r.error;
  EXPECT_EQ(r.error.find('\n'), std::string::npos) << "one line";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CourseRejects,
    ::testing::Values(BadCase{"MissingHeader", "0,1,0\n", "c.csv:1: expected the header"},
                      BadCase{"WrongHeader", "x,y\n0,1\n", "c.csv:1: expected the header"},
                      BadCase{"Empty", "", "no header"}, BadCase{"OnlyComments", "# nothing\n", "no header"},
                      BadCase{"NoWaypoints", "x,y,theta\n# none\n", "c.csv:2: no waypoints"},
                      BadCase{"NonNumeric", "x,y,theta\n0,abc,0\n", "c.csv:2: y 'abc' is not a number"},
                      BadCase{"TrailingJunk", "x,y,theta\n0,1m,0\n", "c.csv:2: y '1m' is not a number"},
                      BadCase{"EmptyField", "x,y,theta\n0,,0\n", "c.csv:2: empty y field"},
                      BadCase{"NaN", "x,y,theta\n0,1,0\nnan,1,0\n", "c.csv:3: x 'nan' is not finite"},
                      BadCase{"Inf", "x,y,theta\n0,inf,0\n", "c.csv:2: y 'inf' is not finite"},
                      BadCase{"Overflow", "x,y,theta\n1e400,0,0\n", "c.csv:2: x '1e400' is not finite"},
                      BadCase{"TooFewFields", "x,y,theta\n0,1\n", "c.csv:2: expected 3 fields"},
                      BadCase{"TooManyFields", "x,y,theta\n0,1,0,I,4\n",
                              "c.csv:2: expected 3 fields x,y,theta (and an optional shape), found 5"},
                      BadCase{"AbsurdPosition", "x,y,theta\n0,1e5,0\n", "c.csv:2: position"},
                      BadCase{"AbsurdTheta", "x,y,theta\n0,1,720\n", "c.csv:2: theta 720 deg is absurd"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(Course, MissingFileIsReported) {
  const CourseResult r = load_course("/nonexistent/dir/c.csv");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/dir/c.csv:0: cannot open"), std::string::npos);
}

TEST(Course, StartPoseTriplet) {
  Waypoint w;
  std::string e;
  ASSERT_TRUE(parse_pose_triplet("1,2,-90", &w, &e));
  EXPECT_NEAR(w.theta, -M_PI / 2, htetro_test::kDoubleRoundoff);
  EXPECT_FALSE(parse_pose_triplet("1,2", &w, &e));
  EXPECT_NE(e.find("expected 3 fields"), std::string::npos);
}
