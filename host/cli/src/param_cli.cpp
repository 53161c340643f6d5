// `htetro param --port DEV [NAME [VALUE]]`: the firmware's parameters over
// the serial link. Without NAME: every parameter of the one parameter list
// (htetro/param_list.hpp) with its value, unit and range; with NAME: its
// value; with NAME VALUE: sets it (the firmware checks it and stores all
// parameters in its EEPROM). Warns when the firmware's telemetry says its
// stored parameter block was bad at boot (flag kParamsDefaulted).
#include <cstdio>

#include "htetro/link/param_table.hpp"
#include "htetro_host/cli.hpp"
#include "htetro_host/command_line.hpp"
#include "htetro_host/link_cli_util.hpp"
#include "htetro_host/number_parse.hpp"

namespace htetro::host {

namespace {

namespace hl = htetro::link;

std::string param_line(uint8_t id, float value) {
  hl::ParamInfo info{};
  hl::param_info(id, &info);
  char b[200];
  std::snprintf(b, sizeof b, "%-22s = %-12.7g %-8s [%g .. %g]%s", hl::param_name(id),
                static_cast<double>(value), hl::param_unit(id), static_cast<double>(info.min),
                static_cast<double>(info.max), info.writable ? "" : " read-only");
  return b;
}

bool bad_input_nack(hl::Error e) {
  return e == hl::Error::OutOfRange || e == hl::Error::ReadOnly || e == hl::Error::UnknownParam ||
         e == hl::Error::NotFinite;
}

/// Looks at the telemetry of the next 0.1 s for the kParamsDefaulted flag.
void warn_if_defaulted(LinkClient& c, std::ostream& err) {
  const auto until = LinkClient::Clock::now() + std::chrono::milliseconds(100);
  bool defaulted = false, seen = false;
  while (LinkClient::Clock::now() < until && !seen) {
    c.poll(0.02);
    for (const hl::Telemetry& t : c.take_telemetry()) {
      seen = true;
      defaulted = defaulted || (t.flags & hl::flag::kParamsDefaulted);
    }
  }
  if (defaulted) {
    err << "htetro param: warning: the firmware's stored parameters were corrupt or of another version at "
           "boot; "
           "it runs on its defaults (the next set stores them)\n";
  }
}

}  // namespace

int run_param_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  PortArgs port;
  std::vector<std::string> pos;
  CLI::App app(
      "The firmware's parameters over the serial link: without NAME, every parameter with its value, unit "
      "and range; with NAME, its value; with NAME VALUE, sets it (the firmware checks it and stores all "
      "parameters in its EEPROM).",
      "htetro param");
  add_port_options(app, &port);
  app.add_option("NAME VALUE", pos,
                 "a parameter's name (the list names them) and a decimal value in its unit")
      ->expected(0, 2)
      ->type_name("[NAME [VALUE]]");
  if (const int rc = parse_command_line(app, args, out, err); rc >= 0) return rc;
  if (pos.size() > 2) return err << "htetro param: too many arguments (NAME [VALUE])\n", kExitBadInput;
  uint8_t id = 0;
  if (!pos.empty() && !hl::param_from_name(pos[0].c_str(), &id)) {
    return err << "htetro param: unknown parameter '" << pos[0] << "' (htetro param --port DEV lists them)\n",
           kExitBadInput;
  }
  float value = 0.0f;
  if (pos.size() == 2) {
    double v = 0.0;
    if (!parse_decimal(pos[1], &v)) {
      return err << "htetro param: " << pos[0] << ": '" << pos[1] << "' is not a number\n", kExitBadInput;
    }
    value = static_cast<float>(v);
    hl::ParamInfo info{};
    hl::param_info(id, &info);
    const hl::Error e = hl::check_param_value(id, value);
    if (e == hl::Error::ReadOnly)
      return err << "htetro param: " << pos[0] << " is read-only\n", kExitBadInput;
    if (e != hl::Error::Ok) {
      char b[160];
      std::snprintf(b, sizeof b, "%s: %s is outside [%g .. %g] %s%s", pos[0].c_str(), pos[1].c_str(),
                    static_cast<double>(info.min), static_cast<double>(info.max), hl::param_unit(id),
                    info.integer ? " or not a whole number" : "");
      return err << "htetro param: " << b << '\n', kExitBadInput;
    }
  }
  int open_rc = kExitLinkError;
  std::unique_ptr<SerialPort> sp = open_port(port, "param", err, &open_rc);
  if (!sp) return open_rc;
  LinkClient client(*sp);
  if (const int rc = connect_client(client, "param", err)) return rc;
  auto failed = [&](LinkStatus r, uint8_t which) {
    if (r == LinkStatus::Rejected) {
      err << "htetro param: " << hl::param_name(which) << ": " << client.nack_text() << '\n';
      return bad_input_nack(client.nack().error) ? kExitBadInput : kExitLinkError;
    }
    err << "htetro param: " << hl::param_name(which) << ": no answer\n";
    return kExitLinkError;
  };
  if (pos.size() == 2) {
    float now = 0.0f;
    const LinkStatus r = client.set_param(id, value, &now);
    if (r != LinkStatus::Ok) return failed(r, id);
    out << param_line(id, now) << '\n';
    return kExitOk;
  }
  warn_if_defaulted(client, err);
  for (uint8_t k = 0; k < hl::kParamIdLimit; ++k) {
    if (hl::param_name(k) == nullptr || (!pos.empty() && k != id)) continue;
    float v = 0.0f;
    const LinkStatus r = client.get_param(k, &v);
    if (r != LinkStatus::Ok) return failed(r, k);
    out << param_line(k, v) << '\n';
  }
  return kExitOk;
}

}  // namespace htetro::host
