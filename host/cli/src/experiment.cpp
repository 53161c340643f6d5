// `htetro experiment`: the paper's section IV for all seven shapes.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/course_run_options.hpp"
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
  bool no_plots = false, sweep = false, ideal_flag = false;
  std::string profile = "default", config_path;
  bool transients = false, reshape = false;
  std::string plot_dir;       // --reshape: figures of single transitions
  std::string transient;      // empty: from the configuration
  std::string follower_arg;   // --follower NAME; --follower alone: the follower study
  bool localisation = false;  // --localisation: odometry vs localiser vs fused
  uint64_t localisation_runs = 5;
  uint64_t per_shape = 1000;
  CLI::App app(
      "The paper's section IV in simulation for all seven shapes (results.md, logs and figures in DIR), or "
      "one of the studies below.",
      "htetro experiment");
  app.add_option("--out", dir, "the directory the results, logs and figures are written to")
      ->type_name("DIR")
      ->capture_default_str();
  CLI::Option* seed_opt = app.add_option("--seed", seed,
                                         "seed of the disturbances' random numbers; default: the "
                                         "configuration's sim.seed (1)")
                              ->check(unsigned_in(0, UINT64_MAX));
  app.add_option("--jobs", jobs_n, "worker threads running the simulations")
      ->check(unsigned_in(1, 64))
      ->capture_default_str();
  app.add_flag("--no-plots", no_plots, "write no figures (default: figures by the tools/ scripts)");
  CLI::Option* profile_opt = app.add_option("--profile", profile,
                                            std::string("the configuration's defaults: ") + profile_names() +
                                                " (hardware with --sweep)")
                                 ->capture_default_str();
  app.add_flag("--ideal", ideal_flag, "the same as --profile ideal");
  app.add_option("--config", config_path,
                 "a TOML configuration file over the profile's defaults (htetro config)")
      ->type_name("FILE");
  app.add_flag("--sweep", sweep,
               "the disturbance sweep: the hardware profile's disturbances scaled (sweep.md)");
  app.add_option("--transient", transient,
                 "the steering transients: the lambda rule or the ICR path; default: the configuration's "
                 "robot.transient_mode")
      ->check(transient_check());
  app.add_flag("--transients", transients, "the transients study: random steering transients of every shape");
  app.add_option("--transients-per-shape", per_shape, "transients a shape in the --transients study")
      ->check(unsigned_in(1, 100000))
      ->capture_default_str();
  app.add_flag("--reshape", reshape, "the reshape study: all 42 shape transitions (reshape.md)");
  app.add_option("--plot-dir", plot_dir,
                 "with --reshape: figures of single transitions in DIR (implies --reshape)")
      ->type_name("DIR");
  app.add_option("--follower", follower_arg,
                 "with a name: that follower for the runs (default: the configuration's tracker.follower); "
                 "alone: the segments-vs-continuous follower study")
      ->expected(0, 1)
      ->type_name("[segments|continuous]")
      ->check(text_check(
          [](const std::string& f) {
            int n = 0;
            return f.empty() || parse_follower_name(f, &n);
          },
          "needs segments or continuous (or nothing: the study)", ""));
  app.add_flag("--localisation", localisation,
               "the localisation study: odometry vs localiser vs fused poses (localisation.md)");
  app.add_option("--localisation-runs", localisation_runs, "runs a shape and pose source in --localisation")
      ->check(text_check(
          [](const std::string& t) {
            uint64_t n = 0;
            return parse_unsigned_in(t, 1, 100, &n);
          },
          "needs 1..100", "INTEGER in [1 .. 100]"))
      ->capture_default_str();
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  const bool plots = !no_plots, seed_given = seed_opt->count() > 0;
  const bool profile_given = profile_opt->count() > 0 || ideal_flag;
  if (ideal_flag) profile = "ideal";
  if (!plot_dir.empty()) reshape = true;
  double transient_mode = -1.0;  // < 0: from the configuration
  if (!transient.empty()) parse_transient_mode(transient, &transient_mode);
  int follower = -1;  // < 0: from the configuration
  const bool follower_study = app.count("--follower") > 0 && follower_arg.empty();
  if (!follower_arg.empty()) parse_follower_name(follower_arg, &follower);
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
