// `htetro sim`: one course in the in-process simulator (cli.hpp).
#include <cerrno>
#include <cstdlib>

#include "htetro_host/cli.hpp"
#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/log_writer.hpp"
#include "htetro_host/number_parse.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/transform_log.hpp"

namespace htetro::host {

namespace {

bool parse_u64(const std::string& s, uint64_t* out) {
  return parse_unsigned(s, out);
}

bool parse_positive(const std::string& s, double* out) {
  return parse_decimal_in(s, 0.0, 1e7, out);
}

}  // namespace

int run_sim_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    bool err_is_tty) {
  RunOptions o;
  o.course = default_course();
  std::string course_path, log_path, plot_path;
  uint64_t seed = 1;
  bool seed_given = false, quiet = false;
  std::string profile = "default", config_path;
  double transient_mode = -1.0;  // < 0: from the configuration
  int follower = -1;             // < 0: from the configuration
  for (size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    auto value = [&](std::string* v) {
      if (k + 1 >= args.size()) return false;
      *v = args[++k];
      return true;
    };
    std::string v;
    if (a == "--ideal") {
      profile = "ideal";
    } else if (a == "--profile") {
      if (!value(&profile))
        return err << "htetro sim: --profile needs " << profile_names() << '\n', kExitBadInput;
    } else if (a == "--config") {
      if (!value(&config_path)) return err << "htetro sim: --config needs a FILE\n", kExitBadInput;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--transient") {
      if (!value(&v) || !parse_transient_mode(v, &transient_mode)) {
        return err << "htetro sim: --transient needs lambda or icr-path\n", kExitBadInput;
      }
    } else if (a == "--follower") {
      if (!value(&v) || !parse_follower_name(v, &follower)) {
        return err << "htetro sim: --follower needs segments or continuous\n", kExitBadInput;
      }
    } else if (a == "--shape") {
      if (!value(&v) || v.size() != 1 || !htetro::shape_from_letter(v[0], &o.shape)) {
        err << "htetro sim: --shape needs one of I L Z O T S J\n";
        return kExitBadInput;
      }
    } else if (a == "--reshape") {
      if (!value(&v) || v.size() != 1 || !htetro::shape_from_letter(v[0], &o.reshape_to)) {
        err << "htetro sim: --reshape needs one of I L Z O T S J\n";
        return kExitBadInput;
      }
      o.reshape = true;
    } else if (a == "--course") {
      if (!value(&course_path)) return err << "htetro sim: --course needs a FILE\n", kExitBadInput;
    } else if (a == "--log") {
      if (!value(&log_path)) return err << "htetro sim: --log needs a FILE\n", kExitBadInput;
    } else if (a == "--plot") {
      if (!value(&plot_path)) return err << "htetro sim: --plot needs a FILE\n", kExitBadInput;
    } else if (a == "--seed") {
      if (!value(&v) || !parse_u64(v, &seed)) {
        return err << "htetro sim: --seed needs a non-negative integer\n", kExitBadInput;
      }
      seed_given = true;
    } else if (a == "--timeout") {
      if (!value(&v) || !parse_positive(v, &o.timeout)) {
        return err << "htetro sim: --timeout needs a positive number of seconds\n", kExitBadInput;
      }
    } else if (a == "--start") {
      Waypoint w;
      std::string e;
      if (!value(&v) || !parse_pose_triplet(v, &w, &e)) {
        return err << "htetro sim: " << (e.empty() ? "--start needs X,Y,THETA_DEG" : e) << '\n',
               kExitBadInput;
      }
      o.start = {w.x, w.y, w.theta};
    } else if (a == "-h" || a == "--help") {
      out << kUsage;
      return kExitOk;
    } else {
      err << "htetro sim: unknown option '" << a << "'\n" << kUsage;
      return kExitBadInput;
    }
  }
  RunConfig cfg;
  if (const int rc = resolve_run_config("htetro sim", profile, config_path, &cfg, err)) return rc;
  if (seed_given) cfg.sim.seed = seed;
  seed = cfg.sim.seed;
  if (transient_mode >= 0.0) cfg.robot.transient_mode = transient_mode;
  o.params = cfg.robot;
  o.tracker = cfg.tracker;
  if (follower >= 0) o.tracker.follower = follower;
  const bool ideal = cfg.profile == "ideal";
  if (!course_path.empty()) {
    const CourseResult c = load_course(course_path);
    if (!c.ok) {
      err << "htetro sim: " << c.error << '\n';
      return kExitBadInput;
    }
    o.course = c.course;
  }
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
  if (!quiet) {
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
