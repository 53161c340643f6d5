#include "htetro_host/localisation_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/localised_sim_robot.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/runner.hpp"

namespace htetro::host {

namespace {

const htetro::Shape kOrder[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                 htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};
const PoseSource kSources[3] = {PoseSource::Odometry, PoseSource::Localiser, PoseSource::Fused};

struct Job {
  htetro::Shape shape;
  size_t source;
  int run;
  RunSummary s;
  long fixes = 0, fused = 0, gated = 0;  ///< localiser poses delivered; fusion: accepted, gated
};

void run_job(Job& j, const RunConfig& cfg) {
  RunOptions o;
  o.course = default_course();
  o.shape = j.shape;
  o.params = cfg.robot;
  o.tracker = cfg.tracker;
  o.timeout = 200.0;
  SimConfig sim = cfg.sim;
  sim.pose = localisation_study_localiser();
  sim.seed = cfg.sim.seed + static_cast<uint64_t>(j.run);
  SimRobot robot(o.shape, o.params, sim, o.start);
  LocalisedSimRobot lr(robot, kSources[j.source], cfg.fusion, o.shape, o.params, o.start);
  j.s = run_course(lr, &robot.plant(), o);
  j.fixes = lr.localiser_poses();
  if (lr.estimator()) {
    j.fused = lr.estimator()->counts().accepted;
    j.gated = lr.estimator()->counts().gated;
  }
}

struct Figures {
  double track = 0, estimate = 0, final_error = 0, worst_track = 0;
  int runs = 0, done = 0;
  void add(const RunSummary& s) {
    const double t = std::hypot(s.rms_x, s.rms_y);
    track += t;
    estimate += s.pose_error_rms;
    final_error += s.final_true_error;
    worst_track = std::max(worst_track, t);
    ++runs;
    done += s.completed ? 1 : 0;
  }
  double mean(double v) const { return runs > 0 ? v / runs : 0.0; }
};

}  // namespace

PoseSensorConfig localisation_study_localiser() {
  PoseSensorConfig p;
  p.rate_hz = 5.0;
  p.latency = 0.15;
  p.noise_xy_sigma = 0.03;
  p.noise_theta_sigma = 0.02;
  p.jump_rate = 0.05;
  p.jump_xy_sigma = 0.25;
  p.jump_theta_sigma = 0.05;
  p.jump_decay = 0.5;
  p.dropout_rate = 0.0;
  return p;
}

int run_localisation_study(const std::string& dir, const RunConfig& cfg, int runs, unsigned jobs_n,
                           std::ostream& out, std::ostream& err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return err << "htetro experiment: " << dir << ":0: cannot create: " << ec.message() << '\n',
           kExitBadInput;
  std::vector<Job> jobs;
  for (htetro::Shape s : kOrder) {
    for (size_t src = 0; src < std::size(kSources); ++src) {
      for (int r = 0; r < runs; ++r) jobs.push_back({s, src, r, {}});
    }
  }
  run_parallel(jobs.size(), jobs_n, [&](size_t k) { run_job(jobs[k], cfg); });

  std::ofstream csv(dir + "/localisation.csv");
  csv << "shape,source,run,seed,completed,time_s,rms_cross_x_m,rms_cross_y_m,rms_cross_m,estimate_vs_truth_"
         "rms_m,"
         "final_true_error_m,localiser_poses,fixes_fused,fixes_gated\n";
  bool all = true;
  for (const Job& j : jobs) {
    const RunSummary& s = j.s;
    all = all && s.completed;
    char b[320];
    std::snprintf(b, sizeof b, "%c,%s,%d,%llu,%d,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%ld,%ld,%ld\n",
                  htetro::shape_letter(j.shape), pose_source_name(kSources[j.source]), j.run,
                  static_cast<unsigned long long>(cfg.sim.seed + static_cast<uint64_t>(j.run)),
                  s.completed ? 1 : 0, s.time, s.rms_x, s.rms_y, std::hypot(s.rms_x, s.rms_y),
                  s.pose_error_rms, s.final_true_error, j.fixes, j.fused, j.gated);
    csv << b;
  }
  csv.close();

  const PoseSensorConfig loc = localisation_study_localiser();
  const FusionConfig& fu = cfg.fusion;
  std::ofstream f(dir + "/localisation.md");
  char head[1400];
  std::snprintf(
      head, sizeof head,
      "# Localisation: odometry only, the localiser alone, the two fused\n\n"
      "Simulation profile %s, seeds %llu..%llu (the same seeds for every source), the real firmware on the "
      "SITL board, the paper's course, every shape, start (0, 0, 0). Localiser: %.0f Hz, %.0f ms latency, "
      "noise %.0f mm per axis and %.2f deg, jumps of %.2f m / %.1f deg (one sigma per axis) %.2f per second "
      "on average decaying over %.1f s. Odometry: dead reckoning from the firmware's telemetry (wheel "
      "encoder counts, steering angles). Fused: PoseEstimator (latency replay, jump gate %.1f sigma) with "
      "odometry %.3f m/sqrt(m), %.3f rad/sqrt(m+rad) and localiser %.3f m, %.3f rad ([fusion] of the "
      "config). Odometry and fused poses go to the tracker at 10 Hz, the localiser's at its 5 Hz.\n\n"
      "Columns: true RMS = RMS over the run of the true centroid's distance from the reference segment "
      "[m] (what `htetro sim` prints as X and Y, as their norm); estimate = RMS of |pose the tracker used - "
      "true pose| [m]; final = true distance to the last waypoint [m]. Means over the seeds; worst = the "
      "largest true RMS of one run.\n\n",
      cfg.profile.c_str(), static_cast<unsigned long long>(cfg.sim.seed),
      static_cast<unsigned long long>(cfg.sim.seed + static_cast<uint64_t>(runs - 1)), loc.rate_hz,
      loc.latency * 1e3, loc.noise_xy_sigma * 1e3, loc.noise_theta_sigma * 180.0 / M_PI, loc.jump_xy_sigma,
      loc.jump_theta_sigma * 180.0 / M_PI, loc.jump_rate, loc.jump_decay, fu.gate_sigma, fu.odom_xy_std,
      fu.odom_theta_std, fu.pose_xy_std, fu.pose_theta_std);
  f << head;
  f << "| shape | odometry: true RMS / estimate / final [m] | localiser: true RMS / estimate / final [m] "
       "| fused: true RMS / estimate / final [m] |\n|---|---|---|---|\n";
  Figures total[3];
  for (htetro::Shape shape : kOrder) {
    Figures per[3];
    for (const Job& j : jobs) {
      if (j.shape != shape) continue;
      per[j.source].add(j.s);
      total[j.source].add(j.s);
    }
    f << "| " << htetro::shape_letter(shape);
    for (const Figures& g : per) {
      char b[120];
      std::snprintf(b, sizeof b, " | %s%.4f / %.4f / %.4f", g.done == g.runs ? "" : "(not all completed) ",
                    g.mean(g.track), g.mean(g.estimate), g.mean(g.final_error));
      f << b;
    }
    f << " |\n";
  }
  f << "| **all** ";
  for (const Figures& g : total) {
    char b[160];
    std::snprintf(b, sizeof b, "| **%.4f** / %.4f / %.4f (worst %.4f, %d/%d done) ", g.mean(g.track),
                  g.mean(g.estimate), g.mean(g.final_error), g.worst_track, g.done, g.runs);
    f << b;
  }
  f << "|\n\nData: localisation.csv (every run, with the localiser poses delivered and the fixes fused and "
       "gated).\n";
  f.close();
  out << "localisation study written to " << dir << "/localisation.md\n";
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
