// `htetro experiment --reshape`: every one of the 42 shape transitions in the
// in-process simulator (SimRobot: the real firmware on the SITL board, the
// articulated plant), each from rest at the origin in the configured
// disturbance profile. Per transition, from the plant's truth: the plan's
// moves and swept angle, the robot time, the anchor's (block 2) drift and
// turn, the peak actual wheel rate and the largest module slip, sampled at
// every telemetry frame the transformer receives. Writes DIR/reshape.md,
// DIR/reshape.csv and (tools/plot_reshape.py) DIR/reshape.png; with a plot
// folder also the time series and figure of O -> I and I -> T
// (TransformLog, tools/plot_transform.py).
#include "htetro_host/reshape_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "htetro_host/exit_status.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/transform_log.hpp"
#include "htetro_host/transformer.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {

namespace {

constexpr double kDeg = 180.0 / M_PI;
const htetro::Shape kOrder[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                 htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};
/// The transitions drawn with --plot-dir (one move; three moves).
const std::pair<htetro::Shape, htetro::Shape> kFigureTransitions[] = {{htetro::Shape::O, htetro::Shape::I},
                                                                      {htetro::Shape::I, htetro::Shape::T}};

std::string pair_name(htetro::Shape a, htetro::Shape b, const char* sep) {
  return std::string(1, htetro::shape_letter(a)) + sep + htetro::shape_letter(b);
}

/// Markdown cells must not contain '|'.
std::string cell(std::string s) {
  std::replace(s.begin(), s.end(), '|', '/');
  return s;
}

bool write_csv(const std::string& path, const std::vector<ReshapeRow>& rows) {
  std::ofstream f(path);
  f << "from,to,ok,steps,swept_deg,seconds,drift_mm,turn_deg,wheel_rate_peak,slip_max,collisions\n";
  char b[256];
  for (const ReshapeRow& r : rows) {
    std::snprintf(b, sizeof b, "%c,%c,%d,%d,%.0f,%.3f,%.3f,%.4f,%.3f,%.4f,%u\n", htetro::shape_letter(r.from),
                  htetro::shape_letter(r.to), r.ok ? 1 : 0, r.steps, r.swept_deg, r.seconds,
                  r.drift_m * 1000.0, r.turn_rad * kDeg, r.wheel_rate_peak, r.slip_max, r.collisions);
    f << b;
  }
  return static_cast<bool>(f);
}

}  // namespace

std::vector<std::pair<htetro::Shape, htetro::Shape>> all_transitions() {
  std::vector<std::pair<htetro::Shape, htetro::Shape>> v;
  for (htetro::Shape a : kOrder) {
    for (htetro::Shape b : kOrder) {
      if (a != b) v.emplace_back(a, b);
    }
  }
  return v;
}

ReshapeRow run_reshape(htetro::Shape from, htetro::Shape to, const RunConfig& cfg, TransformLog* log) {
  SimRobot robot(from, cfg.robot, cfg.sim, Pose2{0.0, 0.0, 0.0});
  const Plant& plant = robot.plant();
  const Pose2 anchor0 = plant.block_pose(1);
  ReshapeRow r;
  r.from = from;
  r.to = to;
  const TelemetryObserver observe = [&](const ModuleTelemetry& t) {
    for (int i = 0; i < 4; ++i) {
      r.wheel_rate_peak =
          std::max({r.wheel_rate_peak, std::fabs(plant.left(i).rate()), std::fabs(plant.right(i).rate())});
      const htetro::Vec2<double> s = plant.module(i).slip;
      r.slip_max = std::max(r.slip_max, std::hypot(s.x, s.y));
    }
    if (log) log->add(robot, t);
  };
  const TransformResult res = transform_robot(robot, from, to, nullptr, observe);
  const Pose2 anchor1 = plant.block_pose(1);
  r.steps = res.plan.step_count;
  r.steps_done = res.steps_done;
  r.swept_deg = res.plan.swept_deg;
  r.seconds = res.ok ? res.seconds : robot.now();
  r.drift_m = std::hypot(anchor1.x - anchor0.x, anchor1.y - anchor0.y);
  r.turn_rad = std::fabs(htetro::sm::wrap_pi(anchor1.theta - anchor0.theta));
  r.collisions = plant.collision_steps();
  r.ok = res.ok && r.collisions == 0;
  r.error = !res.ok        ? res.error
            : r.collisions ? std::to_string(r.collisions) + " plant steps with overlapping blocks"
                           : "";
  return r;
}

void write_reshape_table(std::ostream& f, const std::vector<ReshapeRow>& rows) {
  f << "| from -> to | steps | swept [deg] | time [s] | anchor drift [mm] | anchor turn [deg] "
       "| peak wheel rate [rad/s] | max module slip [m/s] | result |\n"
       "|---|---|---|---|---|---|---|---|---|\n";
  char b[512];
  int ok = 0;
  double drift_max = 0.0, turn_max = 0.0, time_max = 0.0, rate_max = 0.0, slip_max = 0.0, time_sum = 0.0;
  for (const ReshapeRow& r : rows) {
    std::snprintf(b, sizeof b, "| %s | %d | %.0f | %.2f | %.2f | %.3f | %.2f | %.3f | %s |\n",
                  pair_name(r.from, r.to, " -> ").c_str(), r.steps, r.swept_deg, r.seconds,
                  r.drift_m * 1000.0, r.turn_rad * kDeg, r.wheel_rate_peak, r.slip_max,
                  r.ok ? "ok" : cell(r.error).c_str());
    f << b;
    ok += r.ok ? 1 : 0;
    drift_max = std::max(drift_max, r.drift_m);
    turn_max = std::max(turn_max, r.turn_rad);
    time_max = std::max(time_max, r.seconds);
    rate_max = std::max(rate_max, r.wheel_rate_peak);
    slip_max = std::max(slip_max, r.slip_max);
    time_sum += r.seconds;
  }
  std::snprintf(b, sizeof b,
                "\n%d of %zu transitions completed%s; max anchor drift %.2f mm, max anchor turn %.3f deg, "
                "max time %.2f s (mean %.2f s), peak wheel rate %.2f rad/s, max module slip %.3f m/s.\n",
                ok, rows.size(), ok == static_cast<int>(rows.size()) ? " (all)" : "", drift_max * 1000.0,
                turn_max * kDeg, time_max, rows.empty() ? 0.0 : time_sum / static_cast<double>(rows.size()),
                rate_max, slip_max);
  f << b;
}

int run_reshape_study(const ReshapeStudyOptions& opt, std::ostream& out, std::ostream& err) {
  for (const std::string& d : {opt.dir, opt.plot_dir}) {
    if (d.empty()) continue;
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    if (ec)
      return err << "htetro experiment: " << d << ":0: cannot create: " << ec.message() << '\n',
             kExitBadInput;
  }
  const auto pairs = all_transitions();
  std::vector<ReshapeRow> rows(pairs.size());
  const auto wall0 = std::chrono::steady_clock::now();
  run_parallel(pairs.size(), opt.jobs,
               [&](size_t k) { rows[k] = run_reshape(pairs[k].first, pairs[k].second, opt.cfg); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  const std::string md = opt.dir + "/reshape.md";
  std::ofstream f(md);
  if (!f) return err << "htetro experiment: " << md << ":0: cannot write\n", kExitBadInput;
  f << "# hTetro shape transformations in the simulator\n\n"
       "All 42 transitions in the in-process simulator (the real firmware on the SITL board executes\n"
       "the core's plan one hinge move at a time; the articulated plant turns the hinges), profile "
    << opt.cfg.profile << ", seed " << opt.cfg.sim.seed
    << ", each from rest at the origin.\n"
       "Time: robot time from the first move request to the last latch. Anchor: block 2's centre and\n"
       "heading, start to end (plant truth). Peak wheel rate and module slip: plant truth at every\n"
       "telemetry frame. A transition is ok when every move latched and no blocks overlapped.\n\n";
  write_reshape_table(f, rows);
  char b[200];
  std::snprintf(b, sizeof b, "\nSimulated in %.2f s wall clock with %u worker thread(s).\n", wall,
                std::max(1u, opt.jobs));
  f << b;
  f.close();
  if (!write_csv(opt.dir + "/reshape.csv", rows)) {
    return err << "htetro experiment: " << opt.dir << "/reshape.csv:0: cannot write\n", kExitBadInput;
  }
  out << "results written to " << md << b;
  bool all = true;
  for (const ReshapeRow& r : rows) all = all && r.ok;

  if (opt.plots) {
    std::string e;
    if (run_plot_script("plot_reshape.py", {opt.dir}, &e) != 0) {
      err << "htetro experiment: plots failed: " << e << '\n';
    } else {
      out << "figure written to " << opt.dir << "/reshape.png\n";
    }
  }
  if (!opt.plot_dir.empty()) {
    for (const auto& p : kFigureTransitions) {
      TransformLog log;
      const ReshapeRow r = run_reshape(p.first, p.second, opt.cfg, &log);
      const std::string base = opt.plot_dir + "/transform_" + pair_name(p.first, p.second, "_");
      if (!log.write_csv(base + ".csv")) {
        return err << "htetro experiment: " << base << ".csv:0: cannot write\n", kExitBadInput;
      }
      std::snprintf(b, sizeof b, "%g", opt.cfg.robot.block_side);
      const std::string title = pair_name(p.first, p.second, " -> ") + " (" + std::to_string(r.steps) +
                                (r.steps == 1 ? " move, " : " moves, ") + opt.cfg.profile + " profile)";
      std::string e;
      if (run_plot_script("plot_transform.py", {base + ".csv", base + ".png", "--side", b, "--title", title},
                          &e) != 0) {
        err << "htetro experiment: plot failed: " << e << '\n';
      } else {
        out << "figure written to " << base << ".png\n";
      }
    }
  }
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
