// The run log: one CSV row per control (firmware) tick, header first.
// Columns (SI units, radians):
//   t,x,y,theta,x_ref,y_ref,theta_ref,waypoint,
//   per module i = 1..4: beta{i},beta{i}_d,v{i},wl{i},wr{i},m{i}_x,m{i}_y,m{i}_heading,
//   then extras: per module beta{i}_meas,wl{i}_cmd,wr{i}_cmd,slip{i};
//   ex,ey (cross-track error), mode, residual_m, residual_rad, scale, phase,
//   pose_x,pose_y,pose_theta (the tracker's latency-predicted estimate).
// In simulation x, y, theta, beta{i}, v{i}, wl{i}, wr{i} and m{i}_* are the truth.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace htetro::host {

struct LogRow {
  double t = 0, x = 0, y = 0, theta = 0, x_ref = 0, y_ref = 0, theta_ref = 0;
  int waypoint = 0;  ///< 1-based index of the waypoint being tracked
  std::array<double, 4> beta{}, beta_d{}, v{}, wl{}, wr{}, m_x{}, m_y{}, m_heading{};
  std::array<double, 4> beta_meas{}, wl_cmd{}, wr_cmd{}, slip{};
  double ex = 0, ey = 0;
  int mode = 0;
  double residual_m = 0, residual_rad = 0, scale = 1;
  int phase = 0;
  double pose_x = 0, pose_y = 0, pose_theta = 0;
};

/// The header's column names, in order.
std::vector<std::string> log_columns();

class LogWriter {
 public:
  LogWriter() = default;
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  /// Opens (truncates) path and writes the header; false on failure.
  bool open(const std::string& path);
  /// Writes one whole row (a row is never split by a signal: the handlers
  /// only set a flag). A failed write is remembered (failed(), error()).
  void write(const LogRow& r);
  bool is_open() const { return file_ != nullptr; }
  /// Flushes and closes; false when this or any earlier write failed.
  bool close();
  bool failed() const { return failed_; }
  /// "PATH: write error: REASON" once failed(), else "".
  const std::string& error() const { return error_; }

 private:
  void check(int written);
  std::FILE* file_ = nullptr;
  std::string path_;
  bool failed_ = false;
  std::string error_;
};

}  // namespace htetro::host
