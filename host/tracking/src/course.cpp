#include "htetro_host/course.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace htetro::host {

std::string quote_text(const std::string& text, size_t max_chars) {
  std::string out;
  const size_t n = text.size() < max_chars ? text.size() : max_chars;
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\\' || c == '\'') {
      out.push_back('\\');
      out.push_back(static_cast<char>(c));
    } else if (c < 0x20 || c >= 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\x%02x", c);
      out += b;
    } else {
      out.push_back(static_cast<char>(c));
    }
  }
  if (n < text.size()) out += "...";
  return out;
}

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
  if (end != field.c_str() + field.size())
    return std::string(what) + " '" + quote_text(field) + "' is not a number";
  if (!std::isfinite(v) || errno == ERANGE)
    return std::string(what) + " '" + quote_text(field) + "' is not finite";
  *out = v;
  return "";
}

/// Checks three fields x, y, theta[deg] and an optional fourth, the shape
/// letter to transform into at the waypoint; "" when fine.
std::string parse_triplet(const std::vector<std::string>& f, Waypoint* w) {
  if (f.size() != 3 && f.size() != 4) {
    return "expected 3 fields x,y,theta (and an optional shape), found " + std::to_string(f.size());
  }
  if (f.size() == 4) {
    if (f[3].size() != 1 || !htetro::shape_from_letter(f[3][0], &w->shape)) {
      return "shape '" + quote_text(f[3]) + "' is not one of I L Z O T S J";
    }
    w->has_shape = true;
  }
  double x = 0, y = 0, t = 0;
  std::string e = parse_number(f[0], "x", &x);
  if (e.empty()) e = parse_number(f[1], "y", &y);
  if (e.empty()) e = parse_number(f[2], "theta", &t);
  if (!e.empty()) return e;
  if (std::fabs(x) > kCourseCoordinateMax || std::fabs(y) > kCourseCoordinateMax) {
    return "position (" + quote_text(f[0]) + ", " + quote_text(f[1]) + ") m is absurd (limit +-1000 m)";
  }
  if (std::fabs(t) > kCourseThetaMaxDeg)
    return "theta " + quote_text(f[2]) + " deg is absurd (limit +-360 deg)";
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
    if (line.size() > kCourseLineMax) {
      return fail(number, "line longer than " + std::to_string(kCourseLineMax) + " characters ('" +
                              quote_text(line) + "')");
    }
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    if (!header) {
      std::string h;
      for (char c : t) {
        if (c != ' ' && c != '\t') h.push_back(c);
      }
      if (h != "x,y,theta" && h != "x,y,theta,shape") {
        return fail(number,
                    "expected the header 'x,y,theta' or 'x,y,theta,shape', found '" + quote_text(t) + "'");
      }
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
  CourseResult r;
  const std::string name = quote_text(path, 200);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    r.error = name + ":0: cannot open file";
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.error = name + ":0: not a regular file";
    return r;
  }
  if (static_cast<unsigned long long>(st.st_size) > kCourseFileBytesMax) {
    r.error = name + ":0: larger than " + std::to_string(kCourseFileBytesMax) + " bytes";
    return r;
  }
  std::ifstream f(path);
  if (!f) {
    r.error = name + ":0: cannot open file";
    return r;
  }
  return parse_course(f, name);
}

Course default_course() {
  Course c;
  c.waypoints = {
      {{0.0, 1.2, 0.0}}, {{0.5, 1.2, 0.0}}, {{0.8, 2.5, 0.0}}, {{0.3, 2.5, 0.0}}, {{0.0, 5.0, 0.0}}};
  return c;
}

bool parse_pose_triplet(const std::string& text, Waypoint* out, std::string* error) {
  const std::string e = parse_triplet(split_commas(text), out);
  if (!e.empty()) {
    *error = "start pose '" + quote_text(text) + "': " + e;
    return false;
  }
  return true;
}

}  // namespace htetro::host
