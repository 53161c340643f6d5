// `htetro shape | unlock | clear-faults`: the lock commands (cli.hpp); they share
// the connection and the report of the state that follows.
#include <cstdio>
#include <memory>
#include <optional>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/link_cli_util.hpp"
#include "htetro_host/link_client.hpp"
#include "htetro_host/serial_robot.hpp"
#include "htetro_host/transformer.hpp"

namespace htetro::host {

int run_lock_command(const std::string& cmd, const std::vector<std::string>& args, std::ostream& out,
                     std::ostream& err) {
  PortArgs port;
  htetro::Shape shape = htetro::Shape::O;
  std::string letter;
  const char* what =
      cmd == "shape" ? "Latches the robot in SHAPE: transforms by the core's plan when latched in one of the "
                       "seven shapes, or confirms the shape an unlocked body's switches read."
      : cmd == "unlock" ? "Releases the shape lock (the link's ReleaseLock command)."
                        : "Clears the firmware's latched faults.";
  CLI::App app(what, "htetro " + cmd);
  add_port_options(app, &port);
  if (cmd == "shape")
    app.add_option("SHAPE", letter, "the shape to latch")->check(shape_letter_check())->required();
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  if (cmd == "shape") htetro::shape_from_letter(letter[0], &shape);
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, cmd.c_str(), err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  if (const int rc = connect_client(client, cmd.c_str(), err)) return rc;
  if (cmd == "shape") {
    // Latched in one of the seven shapes: transform by the core's plan, the
    // firmware executing each hinge move. Unlocked: confirm the shape the
    // body is in (its switches must all be closed).
    std::optional<link::Telemetry> now;
    const auto wait_until = LinkClient::Clock::now() + std::chrono::milliseconds(500);
    while (!now && LinkClient::Clock::now() < wait_until) {
      client.poll(0.02);
      for (const link::Telemetry& t : client.take_telemetry()) now = t;
    }
    if (!now) return err << "htetro shape: no telemetry\n", kExitLinkError;
    if (now->mode == link::RunMode::Faulted) {
      return err << "htetro shape: faults latched (" << fault_names(now->faults) << "); clear them first\n",
             kExitLinkError;
    }
    const bool latched = (now->flags & link::flag::kLocked) != 0 && now->lattice != link::kNoLattice;
    const htetro::HingeAnglesDeg here =
        latched ? htetro::lattice_state_angles(now->lattice) : htetro::HingeAnglesDeg{};
    const htetro::HingeAnglesDeg named = htetro::hinge_angles_deg(now->shape);
    const bool in_shape =
        latched && here.h[0] == named.h[0] && here.h[1] == named.h[1] && here.h[2] == named.h[2];
    if (in_shape && now->shape == shape) {
      out << "already latched in shape " << htetro::shape_letter(shape) << '\n';
      return kExitOk;
    }
    htetro::Shape body = now->shape;
    if (!latched && htetro::shape_from_switches(now->switches, &body)) {
      // Unlocked, but the switches say which shape the body is in: latch it first.
      out << "unlocked; the switches read shape " << htetro::shape_letter(body) << ": latching it\n";
    }
    if (in_shape || (!latched && htetro::shape_from_switches(now->switches, &body) && body != shape)) {
      SerialRobot robot(client, body, htetro::RobotParams<double>(), Pose2{}, SerialRobotConfig{});
      std::string e;
      if (robot.connect(&e) != LinkStatus::Ok) return err << "htetro shape: " << e << '\n', kExitLinkError;
      out << "transforming " << htetro::shape_letter(body) << " -> " << htetro::shape_letter(shape) << '\n';
      const TransformResult tr = transform_robot(robot, body, shape, &out);
      if (!tr.ok) {
        // Refused before anything moved (e.g. the robot is driving): a bad
        // request, exit 2; a move that failed on the way: a robot error, 3.
        const bool refused_first = tr.steps_done == 0 && tr.error.find(": refused: ") != std::string::npos;
        err << "htetro shape: " << tr.error << '\n';
        return refused_first ? kExitBadInput : kExitLinkError;
      }
      char b[96];
      std::snprintf(b, sizeof b, "shape %c latched: %d moves in %.1f s\n", htetro::shape_letter(shape),
                    tr.steps_done, tr.seconds);
      out << b;
      return kExitOk;
    }
  }
  LinkStatus r = LinkStatus::Ok;
  if (cmd == "unlock") {
    r = client.release_lock();
  } else if (cmd == "clear-faults") {
    r = client.clear_faults();
  } else {
    r = client.stop();
    if (r == LinkStatus::Ok) r = client.set_shape(shape);
    if (r == LinkStatus::Ok) r = client.confirm_shape(shape);
  }
  if (r != LinkStatus::Ok) {
    err << "htetro " << cmd << ": " << (r == LinkStatus::Rejected ? client.nack_text() : "no answer") << '\n';
    return kExitLinkError;
  }
  // Report the state a little later (the lock needs its switches and a tick).
  const auto until = LinkClient::Clock::now() + std::chrono::milliseconds(cmd == "shape" ? 3000 : 200);
  std::optional<link::Telemetry> last;
  while (LinkClient::Clock::now() < until) {
    client.poll(0.02);
    for (const link::Telemetry& t : client.take_telemetry()) last = t;
    if (cmd == "shape" && last && (last->flags & link::flag::kLocked) && last->shape == shape) break;
  }
  if (!last) return err << "htetro " << cmd << ": no telemetry\n", kExitLinkError;
  out << "mode " << mode_name(last->mode) << ", shape " << htetro::shape_letter(last->shape) << ", "
      << ((last->flags & link::flag::kLocked) ? "locked" : "unlocked") << ", faults "
      << fault_names(last->faults) << '\n';
  if (cmd == "shape" && !((last->flags & link::flag::kLocked) && last->shape == shape)) {
    err << "htetro shape: the robot did not lock in shape " << htetro::shape_letter(shape) << '\n';
    return kExitLinkError;
  }
  return kExitOk;
}

}  // namespace htetro::host
