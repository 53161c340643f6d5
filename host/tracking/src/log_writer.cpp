#include "htetro_host/log_writer.hpp"

#include <cerrno>
#include <cstring>

namespace htetro::host {

std::vector<std::string> log_columns() {
  std::vector<std::string> c = {"t", "x", "y", "theta", "x_ref", "y_ref", "theta_ref", "waypoint"};
  for (int i = 1; i <= 4; ++i) {
    const std::string n = std::to_string(i);
    for (const char* f : {"beta", "beta_d", "v", "wl", "wr", "m_x", "m_y", "m_heading"}) {
      const std::string s(f);
      if (s == "beta_d")
        c.push_back("beta" + n + "_d");
      else if (s[0] == 'm')
        c.push_back("m" + n + s.substr(1));
      else
        c.push_back(s + n);
    }
  }
  for (int i = 1; i <= 4; ++i) {
    const std::string n = std::to_string(i);
    c.push_back("beta" + n + "_meas");
    c.push_back("wl" + n + "_cmd");
    c.push_back("wr" + n + "_cmd");
    c.push_back("slip" + n);
  }
  for (const char* f : {"ex", "ey", "mode", "residual_m", "residual_rad", "scale", "phase", "pose_x",
                        "pose_y", "pose_theta"}) {
    c.push_back(f);
  }
  return c;
}

LogWriter::~LogWriter() {
  close();
}

bool LogWriter::open(const std::string& path) {
  close();
  failed_ = false;
  error_.clear();
  path_ = path;
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) return false;
  const std::vector<std::string> c = log_columns();
  for (size_t k = 0; k < c.size(); ++k) check(std::fprintf(file_, "%s%s", k ? "," : "", c[k].c_str()));
  check(std::fputc('\n', file_));
  return true;
}

void LogWriter::check(int written) {
  if (written >= 0 || failed_) return;
  failed_ = true;
  error_ = path_ + ": write error: " + std::strerror(errno);
}

void LogWriter::write(const LogRow& r) {
  if (file_ == nullptr || failed_) return;
  std::FILE* f = file_;
  std::fprintf(f, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%d", r.t, r.x, r.y, r.theta, r.x_ref, r.y_ref,
               r.theta_ref, r.waypoint);
  for (size_t i = 0; i < 4; ++i) {
    std::fprintf(f, ",%.6f,%.6f,%.6f,%.5f,%.5f,%.6f,%.6f,%.6f", r.beta[i], r.beta_d[i], r.v[i], r.wl[i],
                 r.wr[i], r.m_x[i], r.m_y[i], r.m_heading[i]);
  }
  for (size_t i = 0; i < 4; ++i) {
    std::fprintf(f, ",%.6f,%.5f,%.5f,%.6f", r.beta_meas[i], r.wl_cmd[i], r.wr_cmd[i], r.slip[i]);
  }
  check(std::fprintf(f, ",%.6f,%.6f,%d,%.6f,%.6f,%.5f,%d,%.6f,%.6f,%.6f\n", r.ex, r.ey, r.mode, r.residual_m,
                     r.residual_rad, r.scale, r.phase, r.pose_x, r.pose_y, r.pose_theta));
  if (std::ferror(f) && !failed_) check(-1);
}

bool LogWriter::close() {
  if (file_ == nullptr) return !failed_;
  errno = 0;
  if (std::fflush(file_) != 0) check(-1);
  if (std::fclose(file_) != 0) check(-1);
  file_ = nullptr;
  return !failed_;
}

}  // namespace htetro::host
