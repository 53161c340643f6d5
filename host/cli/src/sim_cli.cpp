// `htetro sim`: one course in the in-process simulator (cli.hpp).
#include <cstdio>

#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/course_run_options.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/transform_log.hpp"

namespace htetro::host {

int run_sim_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    bool err_is_tty) {
  RunOptions o;
  o.course = default_course();
  CourseRunArgs run;
  std::string plot_path, reshape;
  uint64_t seed = 1;
  bool ideal = false, sil = false;
  std::string profile = "default", config_path;
  CLI::App app(
      "One course in the in-process simulator: the real firmware on the simulated board, the tracker on the "
      "host side, disturbances by the profile and the configuration file.",
      "htetro sim");
  add_course_run_options(app, &run, "the configuration's robot.transient_mode",
                         "the configuration's tracker.follower");
  app.add_option("--reshape", reshape, "transform into shape S (the core's plan) before the course")
      ->check(shape_letter_check())
      ->type_name("S");
  app.add_option("--plot", plot_path,
                 "a PNG of the run (tools/plot_run.py); with a transformation also FILE_transform.png")
      ->type_name("FILE");
  CLI::Option* seed_opt =
      app.add_option("--seed", seed,
                     "seed of the disturbances' random numbers; default: the configuration's sim.seed (1)")
          ->check(unsigned_in(0, UINT64_MAX));
  app.add_option("--profile", profile, std::string("the configuration's defaults: ") + profile_names())
      ->capture_default_str();
  app.add_flag("--ideal", ideal,
               "the same as --profile ideal: no noise, latency, encoder error or motor lag");
  app.add_option("--config", config_path,
                 "a TOML configuration file over the profile's defaults (htetro config); the command line "
                 "wins over it")
      ->type_name("FILE");
  app.add_flag(
      "--sil", sil,
      "run through htetro-fw-sim on a pseudo-terminal instead (htetro sim --sil --help: its options)");
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  if (ideal) profile = "ideal";
  if (!reshape.empty()) {
    o.reshape = true;
    htetro::shape_from_letter(reshape[0], &o.reshape_to);
  }
  std::string& log_path = run.log_path;
  RunConfig cfg;
  if (const int rc = resolve_run_config("htetro sim", profile, config_path, &cfg, err)) return rc;
  if (seed_opt->count() > 0) cfg.sim.seed = seed;
  seed = cfg.sim.seed;
  double transient_mode = -1.0;  // < 0: from the configuration
  int follower = -1;             // < 0: from the configuration
  if (const int rc = apply_course_run_args(run, "htetro sim", &o, &transient_mode, &follower, err)) return rc;
  if (transient_mode >= 0.0) cfg.robot.transient_mode = transient_mode;
  o.params = cfg.robot;
  o.tracker = cfg.tracker;
  if (follower >= 0) o.tracker.follower = follower;
  ideal = cfg.profile == "ideal";
  LogWriter log;
  std::string tmp_log;
  if (log_path.empty() && !plot_path.empty()) log_path = tmp_log = plot_path + ".csv";
  if (!log_path.empty()) {
    if (!log.open(log_path)) {
      err << "htetro sim: " << log_path << ":0: cannot write the log\n";
      return kExitBadInput;
    }
    o.log = &log;
  }
  const SimConfig& sim = cfg.sim;
  if (!run.quiet) {
    o.progress = &err;
    o.progress_tty = err_is_tty;
  }
  TransformLog transform_log;
  if (!plot_path.empty()) o.transform_log = &transform_log;
  const RunSummary s = run_simulation(o, sim);
  const bool log_ok = log.close();
  out << (ideal                      ? "ideal"
          : cfg.profile == "default" ? "disturbed"
                                     : cfg.profile.c_str())
      << " simulation, seed " << seed << (config_path.empty() ? "" : ", config " + config_path)
      << ", transients " << transient_mode_name(o.params.transient_mode) << ", follower "
      << follower_name(o.tracker.follower) << '\n';
  print_summary(out, s, o.shape);
  if (!log_ok) return err << "htetro sim: " << log.error() << '\n', kExitBadInput;
  if (!plot_path.empty()) {
    std::vector<std::pair<double, double>> w;
    for (const Waypoint& p : o.course.waypoints) w.emplace_back(p.x, p.y);
    std::string e;
    const std::string title = std::string("shape ") + htetro::shape_letter(o.shape) +
                              (ideal ? ", ideal" : ", disturbed") + ", seed " + std::to_string(seed);
    if (run_plot_script("plot_run.py",
                        {log_path, plot_path, "--title", title, "--waypoints",
                         waypoint_argument(o.start.x, o.start.y, w)},
                        &e) != 0) {
      err << "htetro sim: plot failed: " << e << " (run data kept in " << log_path << ")\n";
      return kExitToolFailed;
    }
    out << "plot written to " << plot_path << '\n';
    if (!tmp_log.empty()) std::remove(tmp_log.c_str());
    if (!transform_log.rows().empty()) {
      // A run with a transformation: the block outlines at instants of each
      // move, hinge angles, switches and magnets against time.
      const std::string stem = plot_path.size() > 4 && plot_path.compare(plot_path.size() - 4, 4, ".png") == 0
                                   ? plot_path.substr(0, plot_path.size() - 4)
                                   : plot_path;
      const std::string csv = stem + "_transform.csv", png = stem + "_transform.png";
      if (!transform_log.write_csv(csv))
        return err << "htetro sim: cannot write " << csv << '\n', kExitBadInput;
      if (run_plot_script("plot_transform.py",
                          {csv, png, "--side", std::to_string(o.params.block_side), "--title",
                           title + ", transformation"},
                          &e) != 0) {
        err << "htetro sim: transformation plot failed: " << e << " (data kept in " << csv << ")\n";
        return kExitToolFailed;
      }
      out << "transformation plot written to " << png << '\n';
    }
  }
  return s.completed ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
