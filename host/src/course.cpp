#include "htetro_host/course.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace htetro::host {
namespace {

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const size_t a = s.find_first_not_of(ws);
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(ws);
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(trim(cur));
  return out;
}

/// Strict number: the whole field, finite. Returns a problem text or "".
std::string parse_number(const std::string& field, const char* what, double* out) {
  if (field.empty()) return std::string("empty ") + what + " field";
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size()) return std::string(what) + " '" + field + "' is not a number";
  if (!std::isfinite(v) || errno == ERANGE) return std::string(what) + " '" + field + "' is not finite";
  *out = v;
  return "";
}

/// Checks three fields x, y, theta[deg]; "" when fine.
std::string parse_triplet(const std::vector<std::string>& f, Waypoint* w) {
  if (f.size() != 3) return "expected 3 fields x,y,theta, found " + std::to_string(f.size());
  double x = 0, y = 0, t = 0;
  std::string e = parse_number(f[0], "x", &x);
  if (e.empty()) e = parse_number(f[1], "y", &y);
  if (e.empty()) e = parse_number(f[2], "theta", &t);
  if (!e.empty()) return e;
  if (std::fabs(x) > kCourseCoordinateMax || std::fabs(y) > kCourseCoordinateMax) {
    return "position (" + f[0] + ", " + f[1] + ") m is absurd (limit +-1000 m)";
  }
  if (std::fabs(t) > kCourseThetaMaxDeg) return "theta " + f[2] + " deg is absurd (limit +-360 deg)";
  w->x = x;
  w->y = y;
  w->theta = t * M_PI / 180.0;
  return "";
}

}  // namespace

CourseResult parse_course(std::istream& in, const std::string& name) {
  CourseResult r;
  std::string line;
  int number = 0;
  bool header = false;
  auto fail = [&](int at, const std::string& what) {
    r.ok = false;
    r.error = name + ":" + std::to_string(at) + ": " + what;
    return r;
  };
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!header) {
      std::string h;
      for (char c : t) {
        if (c != ' ' && c != '\t') h.push_back(c);
      }
      if (h != "x,y,theta") return fail(number, "expected the header 'x,y,theta', found '" + t + "'");
      header = true;
      continue;
    }
    Waypoint w;
    const std::string e = parse_triplet(split_commas(t), &w);
    if (!e.empty()) return fail(number, e);
    if (r.course.waypoints.size() >= kCourseWaypointsMax) return fail(number, "more than 10000 waypoints");
    r.course.waypoints.push_back(w);
  }
  if (in.bad()) return fail(number, "read error");
  if (!header) return fail(number, "no header 'x,y,theta' (empty file?)");
  if (r.course.waypoints.empty()) return fail(number, "no waypoints after the header");
  r.ok = true;
  return r;
}

CourseResult load_course(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    CourseResult r;
    r.error = path + ":0: cannot open file";
    return r;
  }
  return parse_course(f, path);
}

Course default_course() {
  Course c;
  c.waypoints = {{0.0, 1.2, 0.0}, {0.5, 1.2, 0.0}, {0.8, 2.5, 0.0}, {0.3, 2.5, 0.0}, {0.0, 5.0, 0.0}};
  return c;
}

bool parse_pose_triplet(const std::string& text, Waypoint* out, std::string* error) {
  const std::string e = parse_triplet(split_commas(text), out);
  if (!e.empty()) {
    *error = "start pose '" + text + "': " + e;
    return false;
  }
  return true;
}

}  // namespace htetro::host
