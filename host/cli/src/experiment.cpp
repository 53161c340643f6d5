// `htetro experiment`: the paper's section IV for all seven shapes.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "htetro_host/cli.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/follower_study.hpp"
#include "htetro_host/localisation_study.hpp"
#include "htetro_host/number_parse.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/reshape_study.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/sweep.hpp"
#include "htetro_host/transients_study.hpp"

namespace htetro::host {

namespace {

struct Job {
  htetro::Shape shape;
  bool ideal;
  std::string log_path;  // empty: no log
  RunSummary summary;
};

/// cfg: the first table's configuration (profile + config file); the
/// second table (ideal) keeps its tracker and robot parameters.
void run_job(Job& j, const RunConfig& cfg) {
  RunOptions o;
  o.course = default_course();
  o.shape = j.shape;
  o.params = cfg.robot;
  o.tracker = cfg.tracker;
  LogWriter log;
  if (!j.log_path.empty() && log.open(j.log_path)) o.log = &log;
  SimConfig sim = cfg.sim;
  if (j.ideal) {
    sim = SimConfig::ideal();
    sim.seed = cfg.sim.seed;
  }
  j.summary = run_simulation(o, sim);
}

void write_row(std::ostream& f, const Job& j, const char* paper_x, const char* paper_y) {
  char b[400];
  const RunSummary& s = j.summary;
  std::snprintf(b, sizeof b, "| %c | %s | %.1f | %.4f | %.4f | %s | %s | %.4f | %.4f | %.2f | %.3f |\n",
                htetro::shape_letter(j.shape), s.completed ? "yes" : "NO", s.time, s.rms_x, s.rms_y, paper_x,
                paper_y, s.slip_rms, s.slip_max, s.wheel_rate_peak, s.residual_max_m);
  f << b;
}

void write_table(std::ostream& f, const std::vector<Job>& jobs, bool ideal) {
  f << "| shape | completed | time [s] | RMS X [m] | RMS Y [m] | paper RMS X [m] | paper RMS Y [m] "
       "| slip RMS [m/s] | slip max [m/s] | peak wheel rate [rad/s] | max non-concurrency [m] |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Job& j : jobs) {
    if (j.ideal != ideal) continue;
    const char* px = j.shape == htetro::Shape::O ? "0.108" : j.shape == htetro::Shape::S ? "0.129" : "-";
    const char* py = j.shape == htetro::Shape::O ? "0.0623" : j.shape == htetro::Shape::S ? "0.16" : "-";
    write_row(f, j, px, py);
  }
}

}  // namespace

int run_experiment_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string dir = "experiment";
  uint64_t seed = 1;
  unsigned jobs_n = 2;
  bool plots = true, seed_given = false, sweep = false, profile_given = false;
  std::string profile = "default", config_path;
  bool transients = false, reshape = false;
  std::string plot_dir;          // --reshape: figures of single transitions
  double transient_mode = -1.0;  // < 0: from the configuration
  int follower = -1;             // < 0: from the configuration
  bool follower_study = false;
  bool localisation = false;  // --localisation: odometry vs localiser vs fused
  uint64_t localisation_runs = 5;
  uint64_t per_shape = 1000;
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    const bool has = k + 1 < args.size();
    if (a == "--transients") {
      transients = true;
    } else if (a == "--reshape" || (a == "--plot-dir" && has)) {
      reshape = true;
      if (a == "--plot-dir") plot_dir = args[++k];
    } else if (a == "--transients-per-shape" && has) {
      if (!parse_unsigned_in(args[++k], 1, 100000, &per_shape)) {
        return err << "htetro experiment: --transients-per-shape needs 1..100000\n", kExitBadInput;
      }
    } else if (a == "--transient") {
      if (!has || !parse_transient_mode(args[++k], &transient_mode)) {
        return err << "htetro experiment: --transient needs lambda or icr-path\n", kExitBadInput;
      }
    } else if (a == "--follower") {
      // Alone: the segments-vs-continuous study; with a name: that follower for the other runs.
      if (has && parse_follower_name(args[k + 1], &follower)) {
        ++k;
      } else if (has && args[k + 1].rfind("--", 0) != 0) {
        return err << "htetro experiment: --follower needs segments or continuous (or nothing: the study)\n",
               kExitBadInput;
      } else {
        follower_study = true;
      }
    } else if (a == "--localisation") {
      localisation = true;
    } else if (a == "--localisation-runs" && has) {
      if (!parse_unsigned_in(args[++k], 1, 100, &localisation_runs)) {
        return err << "htetro experiment: --localisation-runs needs 1..100\n", kExitBadInput;
      }
    } else if (a == "--out" && has) {
      dir = args[++k];
    } else if (a == "--seed" && has) {
      if (!parse_unsigned(args[++k], &seed)) {
        return err << "htetro experiment: --seed needs a non-negative integer\n", kExitBadInput;
      }
      seed_given = true;
    } else if (a == "--profile" && has) {
      profile = args[++k];
      profile_given = true;
    } else if (a == "--ideal") {
      profile = "ideal";
      profile_given = true;
    } else if (a == "--sweep") {
      sweep = true;
    } else if (a == "--config" && has) {
      config_path = args[++k];
    } else if (a == "--jobs" && has) {
      uint64_t n = 0;
      if (!parse_unsigned_in(args[++k], 1, 64, &n))
        return err << "htetro experiment: --jobs needs 1..64\n", kExitBadInput;
      jobs_n = static_cast<unsigned>(n);
    } else if (a == "--no-plots") {
      plots = false;
    } else {
      err << "htetro experiment: unknown or incomplete option '" << a << "'\n";
      return kExitBadInput;
    }
  }
  if (sweep && !profile_given) profile = "hardware";  // the sweep scales the hardware profile unless told
  RunConfig cfg;
  if (const int rc = resolve_run_config("htetro experiment", profile, config_path, &cfg, err)) return rc;
  if (seed_given) cfg.sim.seed = seed;
  seed = cfg.sim.seed;
  if (transient_mode >= 0.0) cfg.robot.transient_mode = transient_mode;
  if (follower >= 0) cfg.tracker.follower = follower;
  if (follower_study) return run_follower_study(dir, cfg, jobs_n, plots, out, err);
  if (localisation) {
    return run_localisation_study(dir, cfg, static_cast<int>(localisation_runs), jobs_n, out, err);
  }
  if (reshape) return run_reshape_study({dir, plot_dir, cfg, jobs_n, plots}, out, err);
  if (transients) {
    return run_transients_study(dir, cfg, static_cast<int>(per_shape), jobs_n, plots, out, err);
  }
  const bool first_ideal = cfg.profile == "ideal";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return err << "htetro experiment: " << dir << ":0: cannot create: " << ec.message() << '\n',
           kExitBadInput;
  if (sweep) return run_sweep({dir, cfg, config_path, jobs_n, plots}, out, err);

  const htetro::Shape order[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                  htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};
  std::vector<Job> jobs;
  for (bool ideal : {false, true}) {
    for (htetro::Shape s : order) {
      const std::string log = ideal ? "" : dir + "/" + std::string(1, htetro::shape_letter(s)) + ".csv";
      jobs.push_back({s, ideal, log, {}});
    }
  }
  const auto wall0 = std::chrono::steady_clock::now();
  run_parallel(jobs.size(), jobs_n, [&](size_t k) { run_job(jobs[k], cfg); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  double sim_time = 0.0, cpu = 0.0;
  bool all = true;
  for (const Job& j : jobs) {
    sim_time += j.summary.time;
    cpu += j.summary.wall_seconds;
    all = all && j.summary.completed;
  }

  std::ofstream course(dir + "/course.csv");
  course << "x,y,theta\n0,0,0\n";
  for (const Waypoint& w : default_course().waypoints) course << w.x << ',' << w.y << ',' << w.theta << '\n';
  course.close();

  std::ofstream f(dir + "/results.md");
  f << "# hTetro path tracking: the paper's experiment in simulation\n\n"
       "Course (paper section IV): start (0, 0, 0), waypoints (0, 1.2), (0.5, 1.2), (0.8, 2.5), (0.3, 2.5),\n"
       "(0, 5), orientation 0. Seed "
    << seed
    << ". RMS X / Y: error of the true centroid against the nearest point of the\n"
       "active reference segment, split into world X and Y (docs/simulation.md). Paper figures are the\n"
       "hardware results it quotes (only O and S are given).\n\n"
    << (first_ideal                ? "## Ideal simulation (profile ideal"
        : cfg.profile == "default" ? "## Default disturbed simulation (profile default"
                                   : "## Simulation (profile " + cfg.profile)
    << (config_path.empty() ? std::string(")") : ", config " + config_path + ")") << "\n\n";
  write_table(f, jobs, false);
  f << "\n## Ideal simulation (`--ideal`: no noise, latency, encoder error or motor lag)\n\n";
  write_table(f, jobs, true);
  char b[300];
  std::snprintf(b, sizeof b,
                "\nSimulated %.1f s in %.2f s wall clock with %u worker thread(s): sim/wall ratio %.1f "
                "(%.1f per thread).\n",
                sim_time, wall, jobs_n, sim_time / wall, sim_time / cpu);
  f << b << "\nFigures: trajectories.png, steering.png, wheels.png; logs: <shape>.csv.\n";
  f.close();
  out << "results written to " << dir << "/results.md\n" << b;

  if (plots) {
    std::string e;
    if (run_plot_script("plot_experiment.py", {dir}, &e) != 0) {
      err << "htetro experiment: plots failed: " << e << '\n';
    } else {
      out << "figures written to " << dir << "/trajectories.png, steering.png, wheels.png\n";
    }
  }
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
