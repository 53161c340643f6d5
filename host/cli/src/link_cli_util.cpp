// The pieces every command that talks to a firmware over a serial port
// shares: --port/--baud, opening the port, the handshake (link_cli_util.hpp).
#include "htetro_host/link_cli_util.hpp"

#include "htetro_host/cli.hpp"
#include "htetro_host/number_parse.hpp"

namespace htetro::host {

void add_port_options(CLI::App& app, PortArgs* p) {
  app.add_option("--port", p->port, "the firmware's serial device (e.g. /dev/ttyACM0, or a simulator's pty)")
      ->type_name("DEV");
  app.add_option("--baud", p->baud, "the serial rate [baud]")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            uint64_t b = 0;
            if (parse_unsigned_in(text, 1, 4000000, &b) &&
                SerialPort::baud_supported(static_cast<unsigned>(b)))
              return "";
            return "'" + text +
                   "' is not a supported rate (9600 19200 38400 57600 115200 230400 460800 500000 1000000)";
          },
          "RATE"))
      ->capture_default_str();
}

namespace {

/// Exit status for a failed SerialPort::open: a path that is not a serial
/// port is bad input; a missing or busy device is a link error.
int open_failure_code(const std::string& error) {
  return error.find("is not a serial port") != std::string::npos ? kExitBadInput : kExitLinkError;
}

}  // namespace

/// Opens --port; on failure one line on err and *code (if given) the exit
/// status: 2 for a missing --port or a non-tty path, 3 for a device error.
std::unique_ptr<SerialPort> open_port(const PortArgs& p, const char* cmd, std::ostream& err, int* code) {
  if (p.port.empty()) {
    err << "htetro " << cmd << ": --port DEV is required\n";
    if (code) *code = kExitBadInput;
    return nullptr;
  }
  std::string e;
  std::unique_ptr<SerialPort> s = SerialPort::open(p.port, p.baud, &e);
  if (!s) err << "htetro " << cmd << ": " << e << '\n';
  if (!s && code) *code = open_failure_code(e);
  return s;
}

int connect_client(LinkClient& c, const char* cmd, std::ostream& err) {
  std::string e;
  LinkStatus r = LinkStatus::Timeout;
  for (int i = 0; i < 3 && r == LinkStatus::Timeout; ++i) r = c.handshake(&e);
  if (r != LinkStatus::Ok) {
    err << "htetro " << cmd << ": " << e << '\n';
    return kExitLinkError;
  }
  return kExitOk;
}

}  // namespace htetro::host
