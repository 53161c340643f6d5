#include "htetro_host/command_line.hpp"

#include <algorithm>
#include <sstream>

#include "htetro/shape.hpp"
#include "htetro_host/exit_status.hpp"
#include "htetro_host/number_parse.hpp"

namespace htetro::host {

namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

CLI::Validator decimal_in(double lo, double hi, bool lo_inclusive) {
  const std::string range = (lo_inclusive ? "[" : "(") + number_text(lo) + " .. " + number_text(hi) + ")";
  return CLI::Validator(
      [lo, hi, lo_inclusive, range](std::string& text) -> std::string {
        double v = 0.0;
        if (parse_decimal_in(text, lo, hi, &v) || (lo_inclusive && parse_decimal(text, &v) && v == lo))
          return "";
        return "'" + text + "' is not a decimal number in " + range;
      },
      "NUMBER in " + range);
}

CLI::Validator unsigned_in(uint64_t lo, uint64_t hi) {
  const std::string range = "[" + std::to_string(lo) + " .. " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        uint64_t v = 0;
        if (parse_unsigned_in(text, lo, hi, &v)) return "";
        return "'" + text + "' is not a whole number in " + range;
      },
      "INTEGER in " + range);
}

CLI::Validator shape_letter_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        htetro::Shape s = htetro::Shape::O;
        if (text.size() == 1 && htetro::shape_from_letter(text[0], &s)) return "";
        return "'" + text + "' is not one of I L Z O T S J";
      },
      "I|L|Z|O|T|S|J");
}

CLI::Validator text_check(std::function<bool(const std::string&)> accepts, const std::string& refusal,
                          const std::string& shown) {
  return CLI::Validator(
      [accepts, refusal](std::string& text) -> std::string { return accepts(text) ? "" : refusal; }, shown);
}

int parse_command_line(CLI::App& app, const std::vector<std::string>& args, std::ostream& out,
                       std::ostream& err) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    // CLI11 writes a validator's failure "NAME: message"; the message reads on from the name.
    const size_t colon = what.find(": ");
    if (dynamic_cast<const CLI::ValidationError*>(&e) != nullptr && colon != std::string::npos && colon > 0)
      what.erase(colon, 1);
    std::replace(what.begin(), what.end(), '\n', ' ');
    err << app.get_name() << ": " << what << '\n';
    return kExitBadInput;
  }
  return -1;
}

int parse_command_line(CLI::App& app, int argc, char** argv, std::ostream& out, std::ostream& err) {
  return parse_command_line(app, std::vector<std::string>(argv + 1, argv + argc), out, err);
}

}  // namespace htetro::host
