#include "bench.hpp"

#include <chrono>

#include "budget.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/runner.hpp"
#include "link_robot.hpp"

namespace htetro::avrsim {

int run_bench(const Options& opt, std::ostream& out, std::ostream& err) {
  const auto wall0 = std::chrono::steady_clock::now();
  htetro::host::RunOptions ro;
  ro.course = htetro::host::default_course();
  ro.shape = opt.shape;
  ro.timeout = 300.0;
  Options o = opt;
  o.start = ro.start;
  AvrSim sim(o);
  std::string e;
  if (!sim.load(&e)) {
    err << "htetro-avr-sim: " << e << "\n";
    return 1;
  }
  FirmwareLink link(sim);
  BenchExtra x;
  x.shape = std::string(1, htetro::shape_letter(opt.shape));
  if (!link.connect(opt.shape, &e)) {
    err << "htetro-avr-sim --bench: " << e << "\n";
    out << budget_json(sim, x) << std::endl;
    return 1;
  }
  LinkRobot robot(link, o.sim.pose, o.sim.seed);
  const htetro::host::RunSummary s = htetro::host::run_course(robot, &sim.plant(), ro);
  x.course_completed = s.completed;
  x.course_time_s = s.time;
  htetro::host::print_summary(err, s, opt.shape);
  err << "htetro-avr-sim --bench: " << sim.time_s() << " s simulated in "
      << std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count() << " s\n";
  out << budget_json(sim, x) << std::endl;
  return s.completed ? 0 : 1;
}

}  // namespace htetro::avrsim
