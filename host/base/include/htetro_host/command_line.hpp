// Command lines by CLI11 (Debian libcli11-dev), with the one strict number
// rule of number_parse.hpp: every numeric option is checked on its text
// (digits, one '.', an exponent; no hex, no trailing characters, no inf/nan)
// before CLI11 converts it. Bad options -> one line naming the option, exit 2.
// A validator's message follows the option's name: "cmd: --opt '5x' is not
// a decimal number in (0 .. 1e+07)", "cmd: --follower needs segments or continuous".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace htetro::host {

/// A decimal number lo < v < hi by the strict rule (lo <= v with lo_inclusive).
CLI::Validator decimal_in(double lo, double hi, bool lo_inclusive = false);
/// A whole number lo <= v <= hi by the strict rule (decimal digits only).
CLI::Validator unsigned_in(uint64_t lo, uint64_t hi);
/// One of the seven shape letters I L Z O T S J.
CLI::Validator shape_letter_check();
/// A text option `accepts` takes; otherwise the message `refusal` (after the
/// option's name: "needs segments or continuous"). `shown`: the form --help gives.
CLI::Validator text_check(std::function<bool(const std::string&)> accepts, const std::string& refusal,
                          const std::string& shown);

/// Parses args (without the program name) into app. Returns -1 when the
/// command should run; otherwise its exit status: 0 after --help (printed
/// on out), 2 after one line "name: what" (naming the option) on err.
int parse_command_line(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                       std::ostream& err);
/// The same for main()'s argc/argv.
int parse_command_line(CLI::App& app, int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace htetro::host
