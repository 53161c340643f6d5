#include "bench.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <thread>

#include "budget.hpp"
#include "htetro/link/param_table.hpp"
#include "htetro_host/byte_transport.hpp"
#include "htetro_host/course.hpp"
#include "htetro_host/link_client.hpp"
#include "htetro_host/runner.hpp"
#include "htetro_host/serial_robot.hpp"
#include "htetro_host/transient_mode_refusal.hpp"
#include "pacing.hpp"

namespace htetro::avrsim {

namespace host = htetro::host;

// The host end is the code `htetro track` runs (LinkClient + SerialRobot,
// odometry poses, run_course without a truth plant), over an in-process
// byte pipe instead of the pty; the simulation runs on its own thread,
// paced to real time like `htetro-avr-sim` serving the pty.
int run_bench(const Options& opt, std::ostream& out, std::ostream& err, double transient_mode) {
  host::RunOptions ro;
  if (transient_mode >= 0.0) ro.params.transient_mode = transient_mode;
  ro.course = host::default_course();
  ro.shape = opt.shape;
  ro.timeout = 120.0;  // the course takes ~40 s
  Options o = opt;
  o.start = ro.start;
  AvrSim sim(o);
  if (const char* profile = std::getenv("HTETRO_AVR_PROFILE")) sim.set_profile_path(profile);
  std::string e;
  if (!sim.load(&e)) {
    err << "htetro-avr-sim: " << e << "\n";
    return 1;
  }
  auto pipe = host::make_byte_pipe();
  host::BytePipeEnd& host_end = *pipe.first;
  host::BytePipeEnd& fw_end = *pipe.second;
  std::atomic<bool> stop{false};
  PacingReport pacing;
  bool core_ok = true;
  HostIo io;
  io.read = [&fw_end](std::vector<uint8_t>* in) {
    uint8_t b = 0;
    while (fw_end.pop(&b)) in->push_back(b);
  };
  io.write = [&fw_end](const std::vector<uint8_t>& bytes) { fw_end.write(bytes.data(), bytes.size()); };
  std::thread runner([&] {
    core_ok = run_real_time(sim, io, stop, 0.0, &pacing, &err);
    fw_end.close();  // the host sees the link close if the core crashed
  });

  BenchExtra x;
  x.shape = std::string(1, htetro::shape_letter(opt.shape));
  host::RunSummary s;
  bool lacks_mode = false;  // an image without the ICR-path mode asked for it: bad input, exit 2
  {
    // The in-process pipe cannot lose frames: the only silence the host can
    // see is simavr lagging behind the wall clock on a loaded machine (CI saw
    // a 251 ms stall), and a crashed core closes the pipe, which the client
    // reports at once. So the bench waits 2 s, not the serial default 0.25 s.
    host::LinkClientConfig link_config;
    link_config.telemetry_timeout = 2.0;
    host::LinkClient client(host_end, link_config);
    host::SerialRobot robot(client, ro.shape, ro.params, ro.start, host::SerialRobotConfig{});
    if (robot.connect(&e) != host::LinkStatus::Ok) {
      err << "htetro-avr-sim --bench: " << e << "\n";
    } else if (const host::LinkStatus ts =
                   transient_mode < 0.0 ? host::LinkStatus::Ok
                                        : client.set_param(static_cast<uint8_t>(link::ParamId::TransientMode),
                                                           static_cast<float>(transient_mode));
               ts != host::LinkStatus::Ok) {
      lacks_mode = host::firmware_lacks_icr_path(ts, client.nack(), transient_mode);
      err << "htetro-avr-sim --bench: " << opt.elf << ": "
          << host::transient_mode_refusal(ts, client.nack(), transient_mode) << "\n";
      client.stop();
    } else {
      s = host::run_course(robot, nullptr, ro);
      if (robot.last_raw()) x.firmware_overruns = robot.last_raw()->overruns;
      client.stop();
      if (s.link != host::LinkStatus::Ok) err << "htetro-avr-sim --bench: " << robot.error() << "\n";
    }
  }
  stop = true;
  runner.join();
  if (lacks_mode) return 2;
  if (!core_ok) err << "htetro-avr-sim --bench: the core stopped (crash)\n";
  x.course_completed = s.completed && core_ok;
  x.course_time_s = s.time;
  // The true pose (the plant), not the host's odometry estimate.
  const auto& last = ro.course.waypoints.back();
  x.final_position_error_m = std::hypot(sim.plant().pose().x - last.x, sim.plant().pose().y - last.y);
  x.pacing = pacing;
  host::print_summary(err, s, opt.shape);
  err << "htetro-avr-sim --bench: " << pacing.sim_s << " s simulated in " << pacing.wall_s
      << " s (real time; largest lag " << pacing.max_lag_s << " s, " << pacing.resyncs << " dropped)\n";
  out << budget_json(sim, x) << std::endl;
  return x.course_completed ? 0 : 1;
}

}  // namespace htetro::avrsim
