// `htetro experiment --transients`: the paper's lambda rule against the
// ICR-path transients (icr_path_transient.hpp), side by side, for all seven
// shapes:
//   1. N random transients per shape on the core alone (ModuleController
//      <double>, ideal steering: beta integrates the commanded rate, 50 Hz):
//      from a random ICR (finite within 3 m, at infinity, 2-30 mm from a
//      module, or the centroid; each module pointing either way) to another;
//      commanded non-concurrency (RMS over ticks, max), and the transient's
//      duration (until every module is within 1 mrad of its target line);
//   2. the paper's course in the simulation (the real firmware on the SITL
//      board, the configured disturbance profile): course time, RMS tracking
//      error, true module slip from the plant, non-concurrency of the set
//      that reaches the wheels (SimRobot::on_tick).
// Writes DIR/transients.md, DIR/transients.csv and (plot_transients.py)
// DIR/transients.png.
#include "htetro_host/transients_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "htetro_host/config_file.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/parallel_jobs.hpp"
#include "htetro_host/plotting.hpp"
#include "htetro_host/runner.hpp"

namespace htetro::host {

namespace {

constexpr double kDt = 0.02;
constexpr int kMaxTicks = 1500;  // 30 s: a transient not done by then counts as not arrived

const htetro::Shape kOrder[7] = {htetro::Shape::I, htetro::Shape::L, htetro::Shape::Z, htetro::Shape::O,
                                 htetro::Shape::T, htetro::Shape::S, htetro::Shape::J};

class Uniform {
 public:
  explicit Uniform(uint64_t seed) : gen_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen_() >> 11) * (1.0 / 9007199254740992.0));
  }

 private:
  std::mt19937_64 gen_;
};

htetro::BodyTwist<double> random_twist(Uniform& u, const htetro::ShapeGeometry<double>& g) {
  const int kind = static_cast<int>(u(0, 4)) % 4;
  const double sign = u(0, 1) < 0.5 ? -1.0 : 1.0;
  if (kind == 0) return htetro::twist_from_icr_point(htetro::Vec2<double>{u(-3, 3), u(-3, 3)}, 0.2 * sign);
  if (kind == 1) {
    const double a = u(-M_PI, M_PI);
    return {0.2 * std::cos(a), 0.2 * std::sin(a), 0.0};
  }
  if (kind == 2) {
    const int m = static_cast<int>(u(0, 4)) % 4;
    const double r = u(0.002, 0.03), a = u(-M_PI, M_PI);
    return htetro::twist_from_icr_point(
        htetro::Vec2<double>{g.axis[m].x + r * std::cos(a), g.axis[m].y + r * std::sin(a)}, 0.8 * sign);
  }
  return {0.0, 0.0, 0.8 * sign};
}

struct CoreStats {
  double sum_sq = 0.0;
  long ticks = 0;
  double max_m = 0.0;
  double duration_sum = 0.0, duration_max = 0.0;  // [s]
  int arrived = 0, count = 0;
  double rms() const { return ticks > 0 ? std::sqrt(sum_sq / static_cast<double>(ticks)) : 0.0; }
};

/// One transient of the core with ideal steering; accumulates into *st.
void core_transient(htetro::Shape shape, bool icr, const htetro::BodyTwist<double>& from,
                    const htetro::BodyTwist<double>& to, Uniform& u, CoreStats* st) {
  htetro::RobotParams<double> p;
  p.transient_mode = icr ? 1.0 : 0.0;
  htetro::ModuleController<double> mc;
  mc.set_params(p);
  mc.set_shape(shape);
  const htetro::ShapeGeometry<double>& g = mc.geometry();
  double beta[4];
  for (int i = 0; i < 4; ++i) {
    const htetro::Vec2<double> v = htetro::point_velocity(from, g.axis[i]);
    beta[i] = std::remainder(std::atan2(v.y, v.x) + (u(0, 1) < 0.5 ? M_PI : 0.0) - g.alpha[i], 2 * M_PI);
  }
  int k = 0;
  bool arrived = false;
  for (; k < kMaxTicks && !arrived; ++k) {
    const htetro::ModuleCommand<double> out = mc.step(to, beta, kDt);
    double phi[4];
    bool use[4];
    for (int i = 0; i < 4; ++i) {
      beta[i] += out.transient.beta_dot[i] * kDt;
      phi[i] = beta[i] + g.alpha[i];
      use[i] = out.target[i].moving;
    }
    const htetro::Concurrency<double> c = htetro::normals_concurrency(g, phi, use, p.parallel_tolerance);
    const double r = c.at_infinity ? 0.0 : c.residual_m;
    st->sum_sq += r * r;
    ++st->ticks;
    st->max_m = std::max(st->max_m, r);
    arrived = true;
    for (int i = 0; i < 4 && arrived; ++i) {
      if (out.target[i].moving && std::fabs(std::remainder(out.target[i].beta_d - beta[i], M_PI)) > 1e-3) {
        arrived = false;
      }
    }
  }
  ++st->count;
  if (arrived) {
    ++st->arrived;
    st->duration_sum += k * kDt;
    st->duration_max = std::max(st->duration_max, k * kDt);
  }
}

struct CourseJob {
  htetro::Shape shape;
  bool icr;
  RunSummary s;
  /// The same run with the encoders' once-per-turn error off
  /// (EncoderConfig::nonlinearity_amp = 0): the slip the rule itself causes.
  RunSummary exact;
};

/// The "AVR cycles" column: "median / max" per shape and rule from
/// avr_cycles.csv in the study's directory (written by fixed_icr_avr_test
/// with HTETRO_AVR_CYCLES_CSV; lines "shape,rule,ticks,min,median,max"),
/// "-" where the file or the line is absent.
std::string avr_cycles(const std::string& dir, char shape, const char* rule) {
  std::ifstream in(dir + "/avr_cycles.csv");
  std::string line;
  const std::string key = std::string(1, shape) + "," + rule + ",";
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    unsigned long long ticks = 0, mn = 0, med = 0, mx = 0;
    if (std::sscanf(line.c_str() + key.size(), "%llu,%llu,%llu,%llu", &ticks, &mn, &med, &mx) == 4) {
      return std::to_string(med) + " / " + std::to_string(mx);
    }
  }
  return "-";
}

}  // namespace

int run_transients_study(const std::string& dir, const RunConfig& cfg, int per_shape, unsigned jobs_n,
                         bool plots, std::ostream& out, std::ostream& err) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    return err << "htetro experiment: " << dir << ":0: cannot create: " << ec.message() << '\n',
           kExitBadInput;

  // 1. Random transients on the core: the same start/target pairs for both rules.
  CoreStats core[7][2];
  for (int si = 0; si < 7; ++si) {
    const htetro::ShapeGeometry<double> g = htetro::shape_geometry<double>(kOrder[si], cfg.robot.block_side);
    for (int mode = 0; mode < 2; ++mode) {
      Uniform u(cfg.sim.seed * 1000003u + static_cast<uint64_t>(si));
      for (int n = 0; n < per_shape; ++n) {
        const htetro::BodyTwist<double> a = random_twist(u, g), b = random_twist(u, g);
        core_transient(kOrder[si], mode == 1, a, b, u, &core[si][mode]);
      }
    }
  }

  // 2. The course in the simulation, both rules.
  std::vector<CourseJob> jobs;
  for (htetro::Shape s : kOrder) {
    for (bool icr : {false, true}) jobs.push_back({s, icr, {}, {}});
  }
  run_parallel(2 * jobs.size(), jobs_n, [&](size_t n) {
    const size_t k = n / 2;
    RunOptions o;
    o.course = default_course();
    o.shape = jobs[k].shape;
    o.params = cfg.robot;
    o.params.transient_mode = jobs[k].icr ? 1.0 : 0.0;
    o.tracker = cfg.tracker;
    if (n % 2 == 0) {
      jobs[k].s = run_simulation(o, cfg.sim);
    } else {
      SimConfig exact = cfg.sim;
      exact.encoder.nonlinearity_amp = 0.0;
      jobs[k].exact = run_simulation(o, exact);
    }
  });

  std::ofstream csv(dir + "/transients.csv");
  csv << "shape,rule,core_rms_m,core_max_m,duration_mean_s,duration_max_s,arrived,count,course_completed,"
         "course_time_s,rms_track_m,slip_rms,slip_max,course_residual_rms_m,course_residual_max_m,slip_"
         "energy,"
         "exact_slip_rms,exact_slip_energy\n";
  std::ofstream f(dir + "/transients.md");
  f << "# Steering transients: the paper's lambda rule vs the ICR path\n\n"
    << per_shape
    << " random transients per shape on the core (ideal steering, 50 Hz; start and target ICRs "
       "finite within 3 m, at infinity, 2-30 mm from a module or at the centroid, modules pointing either "
       "way; "
       "the same pairs for both rules), and the paper's course in the simulation (profile "
    << cfg.profile << ", seed " << cfg.sim.seed
    << "; the real firmware on the SITL board). Non-concurrency: the least-squares distance of the commanded "
       "normals from their common point (concurrency.hpp; 0 when parallel); on the course, of the set that "
       "reaches the wheels (the supervisor's output: measured angle plus the steering rate its wheel rates "
       "carry, over the modules it drives). Duration: until every module is "
       "within 1 mrad of its target line. Slip: true module slip speed in the plant. Tracking: RMS distance "
       "of the centroid from the moving reference. AVR cycles per tick (median / max): the core step on the "
       "ATmega2560 under simavr, from avr_cycles.csv beside this file, made by "
       "`HTETRO_AVR_CYCLES_CSV=docs/results/transients/avr_cycles.csv build/bin/fixed_icr_avr_test` (random "
       "transients per shape: the lambda core's first tick of each, the ICR path's fixed-point ticks with "
       "and "
       "without the slew; tests/avr/icr_vectors.hpp); the firmware's whole tick on the course: "
       "`htetro-avr-sim --bench --transient lambda|icr-path` (README).\n\n"
       "| shape | rule | non-conc. RMS [m] | non-conc. max [m] | duration mean [s] | duration max [s] | "
       "arrived "
       "| course time [s] | RMS tracking [m] | slip RMS [m/s] | slip max [m/s] | course non-conc. RMS [m] "
       "| course non-conc. max [m] | AVR cycles |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool all = true;
  for (int si = 0; si < 7; ++si) {
    for (int mode = 0; mode < 2; ++mode) {
      const CoreStats& c = core[si][mode];
      const RunSummary& s = jobs[static_cast<size_t>(si * 2 + mode)].s;
      all = all && s.completed;
      const double track = std::hypot(s.rms_track_x, s.rms_track_y);
      const double mean = c.arrived > 0 ? c.duration_sum / c.arrived : 0.0;
      char b[600];
      std::snprintf(b, sizeof b,
                    "| %c | %s | %.2e | %.2e | %.2f | %.2f | %d/%d | %s%.2f | %.4f | %.4f | %.4f | %.2e | "
                    "%.2e | %s |\n",
                    htetro::shape_letter(kOrder[si]), mode ? "ICR path" : "lambda", c.rms(), c.max_m, mean,
                    c.duration_max, c.arrived, c.count, s.completed ? "" : "NOT completed ", s.time, track,
                    s.slip_rms, s.slip_max, s.residual_rms_m, s.residual_max_m,
                    avr_cycles(dir, htetro::shape_letter(kOrder[si]), mode ? "icr-path" : "lambda").c_str());
      f << b;
      const RunSummary& x = jobs[static_cast<size_t>(si * 2 + mode)].exact;
      std::snprintf(b, sizeof b,
                    "%c,%s,%.6e,%.6e,%.4f,%.4f,%d,%d,%d,%.3f,%.6f,%.6f,%.6f,%.6e,%.6e,%.6e,%.6f,%.6e\n",
                    htetro::shape_letter(kOrder[si]), mode ? "icr-path" : "lambda", c.rms(), c.max_m, mean,
                    c.duration_max, c.arrived, c.count, s.completed ? 1 : 0, s.time, track, s.slip_rms,
                    s.slip_max, s.residual_rms_m, s.residual_max_m, s.slip_energy, x.slip_rms, x.slip_energy);
      csv << b;
    }
  }
  // The slip the rule itself causes: the same course with the encoders'
  // once-per-turn error off. With it on, a module whose encoder reads A
  // sin(beta + phase) steers that far off its line unseen, and the error's
  // sign flips with the way the module points (beta + pi), so which way each
  // rule leaves each module pointing decides most of the slip above.
  f << "\nThe same course with the encoders' once-per-turn error off (nonlinearity_amp = 0; else as above): "
       "with it on, a module steers A sin(beta + phase) off its line without seeing it (A = "
    << cfg.sim.encoder.nonlinearity_amp
    << " rad here), and the sign of that error flips with the way the module points (beta + pi), so "
       "which way each rule leaves each module pointing decides most of the slip above; this table is "
       "the slip the steering rule itself causes.\n\n"
       "| shape | rule | course time [s] | slip RMS [m/s] | slip max [m/s] |\n|---|---|---|---|---|\n";
  for (int si = 0; si < 7; ++si) {
    for (int mode = 0; mode < 2; ++mode) {
      const RunSummary& s = jobs[static_cast<size_t>(si * 2 + mode)].exact;
      all = all && s.completed;
      char b[200];
      std::snprintf(b, sizeof b, "| %c | %s | %s%.2f | %.4f | %.4f |\n", htetro::shape_letter(kOrder[si]),
                    mode ? "ICR path" : "lambda", s.completed ? "" : "NOT completed ", s.time, s.slip_rms,
                    s.slip_max);
      f << b;
    }
  }
  // The slip RMS is over every tick of the run, so a run that ends sooner
  // has fewer of Align's and Settle's near-zero ticks in it; the energy is
  // not divided by the run's length.
  f << "\nSlip energy: the sum over the modules of slip^2 dt over the course [m^2/s] (the RMS above is "
       "over every tick of the run, so a run that ends sooner has fewer of Align's and Settle's near-zero "
       "ticks in it; the energy is not divided by the run's length), with the encoders' once-per-turn "
       "error on (the first table's runs) and off (the second's).\n\n"
       "| shape | lambda: error on | lambda: error off | ICR path: error on | ICR path: error off |\n"
       "|---|---|---|---|---|\n";
  for (int si = 0; si < 7; ++si) {
    const CourseJob& l = jobs[static_cast<size_t>(si * 2)];
    const CourseJob& r = jobs[static_cast<size_t>(si * 2 + 1)];
    char b[200];
    std::snprintf(b, sizeof b, "| %c | %.2e | %.2e | %.2e | %.2e |\n", htetro::shape_letter(kOrder[si]),
                  l.s.slip_energy, l.exact.slip_energy, r.s.slip_energy, r.exact.slip_energy);
    f << b;
  }
  f << "\nFigure: transients.png. Data: transients.csv.\n";
  f.close();
  csv.close();
  out << "transients study written to " << dir << "/transients.md\n";
  if (plots) {
    std::string e;
    if (run_plot_script("plot_transients.py", {dir}, &e) != 0) {
      err << "htetro experiment: plots failed: " << e << '\n';
    } else {
      out << "figure written to " << dir << "/transients.png\n";
    }
  }
  return all ? kExitOk : kExitTimeout;
}

}  // namespace htetro::host
