// `htetro monitor`: prints the firmware's telemetry, one line a frame (cli.hpp).
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/link_cli_util.hpp"
#include "htetro_host/link_client.hpp"

namespace htetro::host {

namespace {

void print_telemetry(std::ostream& out, const link::Telemetry& t) {
  char b[400];
  std::snprintf(b, sizeof b,
                "t=%10.3f mode=%-11s shape=%c faults=%s beta=[%+.3f %+.3f %+.3f %+.3f] "
                "wheels=[%+.2f %+.2f | %+.2f %+.2f | %+.2f %+.2f | %+.2f %+.2f] sw=0x%02x mag=0x%02x "
                "bad=%u crc=%u rej=%u seq=%u",
                t.time_us * 1e-6, mode_name(t.mode), htetro::shape_letter(t.shape),
                fault_names(t.faults).c_str(), static_cast<double>(t.steer[0]),
                static_cast<double>(t.steer[1]), static_cast<double>(t.steer[2]),
                static_cast<double>(t.steer[3]), static_cast<double>(t.wheel_rate(0)),
                static_cast<double>(t.wheel_rate(1)), static_cast<double>(t.wheel_rate(2)),
                static_cast<double>(t.wheel_rate(3)), static_cast<double>(t.wheel_rate(4)),
                static_cast<double>(t.wheel_rate(5)), static_cast<double>(t.wheel_rate(6)),
                static_cast<double>(t.wheel_rate(7)), t.switches, t.magnets, t.bad_frames, t.bad_crc,
                t.rejected, t.last_seq);
  out << b << '\n' << std::flush;
}

}  // namespace

int run_monitor_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  PortArgs port;
  double duration = -1.0;
  CLI::App app("Prints the firmware's telemetry, one line a frame, reconnecting when the link is lost.",
               "htetro monitor");
  add_port_options(app, &port);
  app.add_option("--duration", duration, "stop after this long [s]; default: until interrupted")
      ->check(decimal_in(0.0, 1e7));
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, "monitor", err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  const auto t0 = LinkClient::Clock::now();
  bool lost_reported = false;
  for (;;) {
    if (duration > 0 && std::chrono::duration<double>(LinkClient::Clock::now() - t0).count() > duration)
      break;
    if (client.poll(0.05) == LinkStatus::Closed || client.telemetry_lost()) {
      if (!lost_reported) err << "htetro monitor: no telemetry, reconnecting...\n";
      lost_reported = true;
      std::string e;
      if (client.since_telemetry() > 1.0 && !sp->reopen(&e)) ::usleep(200000);
    }
    for (const link::Telemetry& t : client.take_telemetry()) {
      lost_reported = false;
      print_telemetry(out, t);
    }
  }
  return kExitOk;
}

}  // namespace htetro::host
