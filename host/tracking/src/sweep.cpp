#include "htetro_host/sweep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "htetro_host/course.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/runner.hpp"

namespace htetro::host {

namespace {

constexpr int kLevels[] = {1, 2, 3, 4};
constexpr uint64_t kSeeds = 3;  ///< seeds base, base+1, base+2

struct SweepRun {
  htetro::Shape shape;
  int level;
  uint64_t seed;
  RunSummary summary;
};

const htetro::Shape kOrder[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                 htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};

struct Cell {
  int completed = 0, n = 0;
  double rms_x = 0, rms_y = 0, rms_x_max = 0, rms_y_max = 0, time = 0, slip = 0;
};

Cell cell(const std::vector<SweepRun>& runs, htetro::Shape s, int level) {
  Cell c;
  for (const SweepRun& r : runs) {
    if (r.shape != s || r.level != level) continue;
    ++c.n;
    c.completed += r.summary.completed ? 1 : 0;
    c.rms_x += r.summary.rms_x;
    c.rms_y += r.summary.rms_y;
    c.rms_x_max = std::max(c.rms_x_max, r.summary.rms_x);
    c.rms_y_max = std::max(c.rms_y_max, r.summary.rms_y);
    c.time += r.summary.time;
    c.slip += r.summary.slip_rms;
  }
  if (c.n > 0) {
    c.rms_x /= c.n;
    c.rms_y /= c.n;
    c.time /= c.n;
    c.slip /= c.n;
  }
  return c;
}

}  // namespace

int run_sweep(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  std::vector<SweepRun> runs;
  for (htetro::Shape s : kOrder) {
    for (int level : kLevels) {
      for (uint64_t k = 0; k < kSeeds; ++k) runs.push_back({s, level, o.config.sim.seed + k, {}});
    }
  }
  const auto wall0 = std::chrono::steady_clock::now();
  run_parallel(runs.size(), o.jobs, [&](size_t k) {
    SweepRun& r = runs[k];
    RunOptions ro;
    ro.course = default_course();
    ro.shape = r.shape;
    ro.params = o.config.robot;
    ro.tracker = o.config.tracker;
    SimConfig sim = scaled_disturbances(o.config.sim, static_cast<double>(r.level));
    sim.seed = r.seed;
    r.summary = run_simulation(ro, sim);
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::ofstream csv(o.dir + "/sweep.csv");
  csv << "shape,level,seed,completed,time,rms_x,rms_y,slip_rms,slip_max\n";
  bool all = true;
  double sim_time = 0.0;
  for (const SweepRun& r : runs) {
    char b[200];
    std::snprintf(b, sizeof b, "%c,%d,%llu,%d,%.3f,%.5f,%.5f,%.5f,%.5f\n", htetro::shape_letter(r.shape),
                  r.level, static_cast<unsigned long long>(r.seed), r.summary.completed ? 1 : 0,
                  r.summary.time, r.summary.rms_x, r.summary.rms_y, r.summary.slip_rms, r.summary.slip_max);
    csv << b;
    all = all && r.summary.completed;
    sim_time += r.summary.time;
  }
  csv.close();

  std::ofstream f(o.dir + "/sweep.md");
  f << "# hTetro disturbance sweep: the paper's course at 1x to 4x profile " << o.config.profile
    << (o.config_path.empty() ? std::string() : " (config " + o.config_path + ")") << "\n\n"
    << "Every effect's magnitude times the level (scaled_disturbances(), docs/simulation.md); seeds "
    << o.config.sim.seed << ".." << o.config.sim.seed + kSeeds - 1
    << " at each level. RMS X / Y: mean over the seeds of the run's RMS error against the\n"
       "active reference segment [m] (max over the seeds in brackets); completed: runs that reached every\n"
       "waypoint. Paper (hardware): O 0.108 / 0.0623 m, S 0.129 / 0.16 m.\n\n"
       "| shape | level | completed | RMS X [m] | RMS Y [m] | slip RMS [m/s] | time [s] |\n"
       "|---|---|---|---|---|---|---|\n";
  for (htetro::Shape s : kOrder) {
    for (int level : kLevels) {
      const Cell c = cell(runs, s, level);
      char b[300];
      std::snprintf(b, sizeof b, "| %c | %dx | %d of %d | %.4f (%.4f) | %.4f (%.4f) | %.4f | %.1f |\n",
                    htetro::shape_letter(s), level, c.completed, c.n, c.rms_x, c.rms_x_max, c.rms_y,
                    c.rms_y_max, c.slip, c.time);
      f << b;
    }
  }
  char b[300];
  std::snprintf(b, sizeof b, "\n%zu runs, %.1f s simulated in %.2f s wall clock with %u worker thread(s).\n",
                runs.size(), sim_time, wall, o.jobs);
  f << b << "\nFigure: sweep.png (RMS X and Y against the level, one line per shape); data: sweep.csv.\n";
  f.close();
  out << "sweep written to " << o.dir << "/sweep.md\n" << b;
  if (o.plots) {
    std::string e;
    if (run_plot_script("plot_sweep.py", {o.dir}, &e) != 0) {
      err << "htetro experiment: sweep plot failed: " << e << '\n';
    } else {
      out << "figure written to " << o.dir << "/sweep.png\n";
    }
  }
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
