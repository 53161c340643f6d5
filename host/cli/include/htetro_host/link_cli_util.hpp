// Shared pieces of the commands that talk to a firmware over a serial port
// (track_cli, monitor_cli, lock_cli and param_cli.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "htetro_host/byte_transport.hpp"
#include "htetro_host/link_client.hpp"

namespace htetro::host {

struct PortArgs {
  std::string port;
  unsigned baud = 115200;
};

/// --port DEV and --baud N on a CLI11 command line (the baud rate strict
/// and one of SerialPort's supported rates).
void add_port_options(CLI::App& app, PortArgs* p);
/// Opens the port; nullptr after one line "htetro cmd: what" on err and, if
/// code is given, the exit status there (2: missing --port or not a tty, 3: device error).
std::unique_ptr<SerialPort> open_port(const PortArgs& p, const char* cmd, std::ostream& err,
                                      int* code = nullptr);
/// Handshakes (3 tries); kExitOk, or kExitLinkError after one line on err.
int connect_client(LinkClient& c, const char* cmd, std::ostream& err);

}  // namespace htetro::host
