// Course files: CSV with the header `x,y,theta` (metres, metres, degrees);
// lines whose first non-blank character is `#` are comments, blank lines are
// skipped. Every problem is reported as one line "FILE:LINE: problem".
#pragma once

#include <istream>
#include <string>
#include <vector>

#include "htetro/shape.hpp"
#include "htetro_host/pose.hpp"

namespace htetro::host {

/// A pose to reach (theta in degrees in the file, radians here).
struct Waypoint : Pose2 {
  /// Optional fourth column `shape`: on reaching this waypoint the robot
  /// stops and transforms into this shape, then goes on.
  bool has_shape = false;
  htetro::Shape shape = htetro::Shape::O;
};

struct Course {
  std::vector<Waypoint> waypoints;
};

struct CourseResult {
  bool ok = false;
  Course course;
  std::string error;  ///< "FILE:LINE: problem" when !ok
};

/// Limits beyond which a value is "absurd" for a floor-cleaning course.
constexpr double kCourseCoordinateMax = 1000.0;  ///< |x|, |y| [m]
constexpr double kCourseThetaMaxDeg = 360.0;     ///< |theta| [deg]
constexpr size_t kCourseWaypointsMax = 10000;
constexpr size_t kCourseFileBytesMax = 1u << 20;  ///< larger course files are refused [bytes]
constexpr size_t kCourseLineMax = 256;            ///< longer lines are refused [characters]

/// Text from a file or the command line made safe for a one-line message:
/// control characters and bytes >= 0x7f as \xNN, a quote as \', at most
/// max_chars of the original, then "..." when cut.
std::string quote_text(const std::string& text, size_t max_chars = 40);

/// Parses a course from a stream; `name` is used in messages.
CourseResult parse_course(std::istream& in, const std::string& name);
/// Opens and parses a course file.
/// Refuses what is not a regular file (devices, FIFOs, directories) and files
/// over kCourseFileBytesMax without reading them.
CourseResult load_course(const std::string& path);
/// The paper's course (section IV): (0,1.2), (0.5,1.2), (0.8,2.5), (0.3,2.5), (0,5), theta 0.
Course default_course();

/// Parses "x,y,theta_deg" (a start pose); false with a message on error.
bool parse_pose_triplet(const std::string& text, Waypoint* out, std::string* error);

}  // namespace htetro::host
