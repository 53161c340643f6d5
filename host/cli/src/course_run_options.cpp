// The options `htetro sim`, `htetro track` and `htetro sim --sil` share
// (course_run_options.hpp).
#include "htetro_host/course_run_options.hpp"

#include "htetro_host/command_line.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/path_follower.hpp"
#include "htetro_host/transient_mode.hpp"

namespace htetro::host {

CLI::Validator follower_check() {
  return text_check(
      [](const std::string& text) {
        int f = 0;
        return parse_follower_name(text, &f);
      },
      "needs segments or continuous", "segments|continuous");
}

CLI::Validator transient_check() {
  return text_check(
      [](const std::string& text) {
        double m = 0.0;
        return parse_transient_mode(text, &m);
      },
      "needs lambda or icr-path", "lambda|icr-path");
}

void add_course_run_options(CLI::App& app, CourseRunArgs* a, const std::string& transient_default,
                            const std::string& follower_default) {
  app.add_option("--shape", a->shape, "the shape the robot runs the course in")
      ->check(shape_letter_check())
      ->type_name("S")
      ->capture_default_str();
  app.add_option(
         "--course", a->course_path,
         "the course: a CSV file 'x,y,theta' of waypoints ([m], [m], [deg]; an optional fourth column "
         "shape transforms there); default: the paper's course")
      ->type_name("FILE");
  app.add_option("--start", a->start, "the start pose X,Y [m] and heading THETA_DEG [deg]")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            Waypoint w;
            std::string e;
            if (parse_pose_triplet(text, &w, &e)) return "";
            const std::string own = "start pose ";  // the option's name says that already
            return e.compare(0, own.size(), own) == 0 ? e.substr(own.size()) : e;
          },
          ""))
      ->type_name("X,Y,THETA_DEG")
      ->capture_default_str();
  app.add_option("--log", a->log_path, "a CSV log of the run, one row per 50 Hz tick (docs/simulation.md)")
      ->type_name("FILE");
  app.add_option("--timeout", a->timeout, "give up (exit 1) after this much robot time [s]")
      ->check(decimal_in(0.0, 1e7))
      ->capture_default_str();
  app.add_flag("--quiet", a->quiet, "no progress display on stderr");
  app.add_option("--transient", a->transient,
                 "the steering transients: the lambda rule or the ICR path; default: " + transient_default)
      ->check(transient_check());
  app.add_option("--follower", a->follower,
                 "segments: the paper's tracker (stops at every waypoint); continuous: blended corners; "
                 "default: " +
                     follower_default)
      ->check(follower_check());
}

int apply_course_run_args(const CourseRunArgs& a, const char* cmd, RunOptions* o, double* transient_mode,
                          int* follower, std::ostream& err) {
  // The validators passed every text: these conversions succeed.
  htetro::shape_from_letter(a.shape[0], &o->shape);
  Waypoint w;
  std::string e;
  parse_pose_triplet(a.start, &w, &e);
  o->start = {w.x, w.y, w.theta};
  o->timeout = a.timeout;
  *transient_mode = -1.0;
  if (!a.transient.empty()) parse_transient_mode(a.transient, transient_mode);
  *follower = -1;
  if (!a.follower.empty()) parse_follower_name(a.follower, follower);
  if (!a.course_path.empty()) {
    const CourseResult c = load_course(a.course_path);
    if (!c.ok) return err << cmd << ": " << c.error << '\n', kExitBadInput;
    o->course = c.course;
  }
  return kExitOk;
}

}  // namespace htetro::host
