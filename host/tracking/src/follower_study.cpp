#include "htetro_host/follower_study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "htetro_host/config_file.hpp"
#include "htetro_host/continuous_follower.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/transient_mode.hpp"
#include "htetro_sim/sim_robot.hpp"

namespace htetro::host {

namespace {

const htetro::Shape kOrder[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                 htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};
const char* kCourseFiles[] = {"zigzag.csv", "heading_on_the_move.csv", "spin_on_the_spot.csv",
                              "corridor.csv"};
/// The runs whose true centroid track goes into follower_traces.csv (and
/// the figure): shape O on the paper's course, each follower at its default.
constexpr htetro::Shape kTraceShape = htetro::Shape::O;

struct Variant {
  int follower;  ///< TrackerConfig::follower
  /// Cruise speed / the configured speed_max; 0: the follower's default
  /// (segments: speed_max; continuous: continuous_cruise_speed).
  double speed_scale;
};
// Each follower at its default, then both at the same speed (1.25 speed_max
// for the segment tracker, speed_max for the continuous follower).
const Variant kVariants[] = {{0, 0.0}, {1, 0.0}, {0, 1.25}, {1, 1.0}};

/// The cruise speed a variant runs at [m/s].
double variant_speed(const Variant& v, const RunConfig& cfg) {
  if (v.speed_scale > 0.0) return cfg.tracker.speed_max * v.speed_scale;
  return v.follower == 1
             ? continuous_cruise_speed(cfg.tracker, cfg.robot.wheel_rate_max, cfg.robot.wheel_radius)
             : cfg.tracker.speed_max;
}

/// The tracker settings of a variant.
TrackerConfig variant_tracker(const Variant& v, const RunConfig& cfg) {
  TrackerConfig t = cfg.tracker;
  t.follower = v.follower;
  if (v.follower == 1) {
    t.cruise_speed = variant_speed(v, cfg);
  } else {
    t.speed_max = variant_speed(v, cfg);
  }
  return t;
}

struct NamedCourse {
  std::string name;
  Course course;
};

struct Job {
  size_t course, variant;
  htetro::Shape shape;
  RunSummary s;
  /// Largest over the interior waypoints of the true centroid's closest
  /// approach to the waypoint [m]: how far the robot passes a corner.
  double corner_miss = 0.0;
  double corner_cut_planned = 0.0;           ///< continuous: the plan's largest corner cut [m]
  bool trace = false;                        ///< keep the true centroid track
  std::vector<std::array<double, 3>> track;  ///< (t [s], x, y [m]) of the true centroid
};

void run_job(Job& j, const NamedCourse& c, const RunConfig& cfg) {
  RunOptions o;
  o.course = c.course;
  o.shape = j.shape;
  o.params = cfg.robot;
  o.tracker = variant_tracker(kVariants[j.variant], cfg);
  o.timeout = 200.0;
  SimRobot robot(o.shape, o.params, cfg.sim, o.start);
  const size_t n = c.course.waypoints.size();
  std::vector<double> closest(n, 1e300);
  const Plant& plant = robot.plant();
  o.true_pose = [&]() -> std::optional<Pose2> {
    const Pose2 p = plant.pose();
    // One sample per 20 ms of the traced runs (the pose loop runs faster).
    if (j.trace && (j.track.empty() || robot.now() >= j.track.back()[0] + 0.02))
      j.track.push_back({robot.now(), p.x, p.y});
    for (size_t k = 0; k < n; ++k) {
      closest[k] =
          std::min(closest[k], std::hypot(p.x - c.course.waypoints[k].x, p.y - c.course.waypoints[k].y));
    }
    return p;
  };
  j.s = run_course(robot, &plant, o);
  for (size_t k = 0; k + 1 < n; ++k) j.corner_miss = std::max(j.corner_miss, closest[k]);
  if (o.tracker.follower == 1) {
    j.corner_cut_planned = ContinuousFollower(o.course, o.start, o.shape, o.params, o.tracker).corner_cut();
  }
}

std::string variant_name(const Variant& v, const RunConfig& cfg) {
  char b[64];
  std::snprintf(b, sizeof b, "%s %.4g m/s%s", follower_name(v.follower), variant_speed(v, cfg),
                v.speed_scale > 0.0 ? "" : " (default)");
  return b;
}

}  // namespace

int run_follower_study(const std::string& dir, const RunConfig& cfg, unsigned jobs_n, bool plots,
                       std::ostream& out, std::ostream& err) {
  const char* env = std::getenv("HTETRO_COURSES_DIR");
  const std::string course_dir = env != nullptr ? env : HTETRO_COURSES_DIR_DEFAULT;
  std::vector<NamedCourse> courses{{"paper", default_course()}};
  for (const char* f : kCourseFiles) {
    const CourseResult c = load_course(course_dir + "/" + f);
    if (!c.ok) return err << "htetro experiment: " << c.error << '\n', kExitBadInput;
    courses.push_back({std::string(f).substr(0, std::string(f).size() - 4), c.course});
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return err << "htetro experiment: " << dir << ":0: cannot create: " << ec.message() << '\n',
           kExitBadInput;

  std::vector<Job> jobs;
  for (size_t c = 0; c < courses.size(); ++c) {
    for (size_t v = 0; v < std::size(kVariants); ++v) {
      for (htetro::Shape s : kOrder) {
        Job j{c, v, s, {}, 0.0, 0.0, false, {}};
        j.trace = c == 0 && s == kTraceShape && kVariants[v].speed_scale == 0.0;
        jobs.push_back(j);
      }
    }
  }
  run_parallel(jobs.size(), jobs_n, [&](size_t k) { run_job(jobs[k], courses[jobs[k].course], cfg); });

  std::ofstream csv(dir + "/follower.csv");
  csv << "course,follower,speed_max,shape,completed,time_s,rms_cross_x_m,rms_cross_y_m,rms_cross_m,err_max_m,"
         "corner_miss_m,corner_cut_planned_m,slip_rms,slip_max,wheel_rate_peak\n";
  std::ofstream f(dir + "/follower.md");
  f << "# Path following: the paper's segment tracker vs the continuous follower\n\n"
    << "Simulation profile " << cfg.profile << ", seed " << cfg.sim.seed
    << " (the real firmware on the SITL board), transients " << transient_mode_name(cfg.robot.transient_mode)
    << ". Every shape on the paper's course and on courses/*.csv, start (0, 0, 0). Segments: stop, align and "
       "settle at every waypoint (the paper). Continuous: corners blended by arcs of radius <= "
    << cfg.tracker.corner_radius
    << " m (and <= half the shorter neighbouring segment), speed limited by lateral acceleration, steering "
       "rate "
       "and wheel rates, stops only at cusps and spins "
       "(host/tracking/include/htetro_host/continuous_follower.hpp). "
       "Each at its default cruise speed (segments: speed_max; continuous: cruise_speed, by default "
       "limit_margin * wheel_rate_max * wheel_radius), then both at one speed (the segment tracker at 1.25 "
       "speed_max, the continuous follower at speed_max).\n\n"
       "Columns: time = course time [s]; RMS cross-track = RMS over the run of the true centroid's distance "
       "from the follower's own reference path (the segment; for the continuous follower its blended path), "
       "the norm of the X and Y figures `htetro sim` prints [m]; max err = its largest value [m]; corner "
       "miss = "
       "the largest, over the interior waypoints, of the true centroid's closest approach to the waypoint "
       "[m] "
       "(the continuous follower passes a corner by design: planned cut in brackets); slip = true module "
       "slip "
       "speed RMS / max [m/s]; wheel = peak true wheel rate [rad/s]. Ranges are min-max over the seven "
       "shapes.\n\n"
       "## Summary (over the seven shapes)\n\n"
       "| course | follower | done | time [s] | RMS cross-track [m] (worst shape) | max err [m] | corner "
       "miss [m] "
       "| slip RMS [m/s] | slip max [m/s] | wheel peak [rad/s] "
       "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  bool all = true;
  for (size_t c = 0; c < courses.size(); ++c) {
    for (size_t v = 0; v < std::size(kVariants); ++v) {
      double t0 = 1e300, t1 = 0, rms = 0, emax = 0, miss = 0, cut = 0, srms = 0, smax = 0, wheel = 0;
      int done = 0;
      for (const Job& j : jobs) {
        if (j.course != c || j.variant != v) continue;
        const RunSummary& s = j.s;
        all = all && s.completed;
        done += s.completed ? 1 : 0;
        const double r = std::hypot(s.rms_x, s.rms_y);
        t0 = std::min(t0, s.time);
        t1 = std::max(t1, s.time);
        rms = std::max(rms, r);
        emax = std::max(emax, s.err_max);
        miss = std::max(miss, j.corner_miss);
        cut = std::max(cut, j.corner_cut_planned);
        srms = std::max(srms, s.slip_rms);
        smax = std::max(smax, s.slip_max);
        wheel = std::max(wheel, s.wheel_rate_peak);
        char b[400];
        std::snprintf(b, sizeof b, "%s,%s,%.3f,%c,%d,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f\n",
                      courses[c].name.c_str(), follower_name(kVariants[v].follower),
                      variant_speed(kVariants[v], cfg), htetro::shape_letter(j.shape), s.completed ? 1 : 0,
                      s.time, s.rms_x, s.rms_y, r, s.err_max, j.corner_miss, j.corner_cut_planned, s.slip_rms,
                      s.slip_max, s.wheel_rate_peak);
        csv << b;
      }
      char b[400], cutb[32] = "";
      if (kVariants[v].follower == 1) std::snprintf(cutb, sizeof cutb, " (%.3f)", cut);
      std::snprintf(b, sizeof b,
                    "| %s | %s | %d/7 | %.2f-%.2f | %.4f | %.4f | %.4f%s | %.4f | %.4f | %.2f |\n",
                    courses[c].name.c_str(), variant_name(kVariants[v], cfg).c_str(), done, t0, t1, rms, emax,
                    miss, cutb, srms, smax, wheel);
      f << b;
    }
  }
  f << "\n## Every run\n\n| course | follower | shape | time [s] | RMS X / Y [m] | RMS cross-track [m] | max "
       "err [m] "
       "| corner miss [m] | slip RMS / max [m/s] | wheel peak [rad/s] "
       "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Job& j : jobs) {
    const RunSummary& s = j.s;
    char b[400];
    std::snprintf(
        b, sizeof b, "| %s | %s | %c | %s%.2f | %.4f / %.4f | %.4f | %.4f | %.4f | %.4f / %.4f | %.2f |\n",
        courses[j.course].name.c_str(), variant_name(kVariants[j.variant], cfg).c_str(),
        htetro::shape_letter(j.shape), s.completed ? "" : "NOT completed ", s.time, s.rms_x, s.rms_y,
        std::hypot(s.rms_x, s.rms_y), s.err_max, j.corner_miss, s.slip_rms, s.slip_max, s.wheel_rate_peak);
    f << b;
  }
  f << "\nFigure: follower.png (shape O, paper's course: paths and speed profiles). Data: follower.csv, "
       "follower_traces.csv, follower_plan.csv.\n";
  f.close();
  csv.close();
  // The figure's data: the true centroid tracks of the traced runs and the
  // continuous follower's plan for the same course and shape.
  std::ofstream tr(dir + "/follower_traces.csv");
  tr << "follower,t_s,x_m,y_m\n";
  for (const Job& j : jobs) {
    for (const auto& q : j.track) {
      char b[128];
      std::snprintf(b, sizeof b, "%s,%.3f,%.5f,%.5f\n", follower_name(kVariants[j.variant].follower), q[0],
                    q[1], q[2]);
      tr << b;
    }
  }
  std::ofstream pl(dir + "/follower_plan.csv");
  pl << "leg,t_s,x_m,y_m,v_mps\n";
  {
    const TrackerConfig t = variant_tracker(kVariants[1], cfg);
    const ContinuousFollower plan(courses[0].course, Pose2{}, kTraceShape, cfg.robot, t);
    double t0 = 0.0;
    for (size_t l = 0; l < plan.legs().size(); ++l) {
      const ContinuousFollower::Leg& leg = plan.legs()[l];
      for (size_t k = 0; k < leg.path.size(); k += 10) {
        const ContinuousFollower::Sample& q = leg.path[k];
        char b[128];
        std::snprintf(b, sizeof b, "%zu,%.4f,%.5f,%.5f,%.5f\n", l, t0 + q.t, q.x, q.y, q.v);
        pl << b;
      }
      t0 += leg.duration();
    }
  }
  tr.close();
  pl.close();
  out << "follower study written to " << dir << "/follower.md\n";
  if (plots) {
    std::string e;
    if (run_plot_script("plot_follower.py", {dir}, &e) != 0) {
      err << "htetro experiment: plots failed: " << e << '\n';
    } else {
      out << "figure written to " << dir << "/follower.png\n";
    }
  }
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
