// Run-time configuration: one TOML file carries the disturbance model
// (SimConfig), the tracker's gains and speeds (TrackerConfig) and the robot
// parameters (RobotParams, named as in the one parameter list
// htetro/param_list.hpp). Used by `htetro sim --config FILE`,
// `htetro experiment --config FILE`; `htetro config` prints the defaults.
//
// File format (every key optional; SI units, radians):
//   profile = "default"      # or "ideal", "hardware" (profile_by_name, htetro_sim/sim_config.hpp):
//                            # the starting point the keys below override
//   [sim]        physics_dt, firmware_rate_hz, seed
//   [sim.motor]  [sim.encoder]  [sim.pose]  [sim.traction]  [sim.geometry]  [sim.hinge]
//                                              the disturbance model
//   [tracker]    TrackerConfig
//   [fusion]     FusionConfig: per-source standard deviations of the pose
//                estimator (`htetro track --config FILE`; --odom-std and
//                --pose-std override them)
//   [robot]      the writable RobotParams rows of the parameter list
// Unknown keys or sections, wrong types, values outside [min, max] and files
// that are not TOML are errors: one line "FILE:LINE: KEY: what" (exit 2).
//
// The loader is a table of rows, config_keys(): section, key, the field,
// min, max, unit, doc. Adding a key = adding ONE row to config_keys() in
// host/tracking/src/config_file.cpp, e.g. for a new SimConfig field
// `double traction = 1.0;` in MotorConfig:
//
//   HTETRO_CONFIG_KEY("sim.motor", "traction", 0.0, 1.0, "-",
//                     "wheel-floor traction factor", sim.motor.traction),
//
// The last argument is the field's path inside RunConfig (any double, int,
// unsigned, uint64_t or bool member, or an array element); its type is
// deduced. The row gives the key its check, its line in `htetro config`
// (with unit, range and doc as comments) and its place in the round-trip
// test (tests/host/test_config_file.cpp checks every row). A new section is
// just a new section string ("sim.battery"); rows of one section should be
// adjacent (printing groups them in table order).
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "htetro/params.hpp"
#include "htetro_host/pose_estimator.hpp"
#include "htetro_host/tracker.hpp"
#include "htetro_sim/sim_config.hpp"

namespace htetro::host {

/// Everything a config file sets.
struct RunConfig {
  std::string profile = "default";  ///< the profile the file started from
  SimConfig sim = SimConfig::disturbed();
  TrackerConfig tracker;
  FusionConfig fusion;  ///< odometry + localiser fusion (htetro track, the localisation study)
  htetro::RobotParams<double> robot;
};

enum class ConfigType : uint8_t { Real, Integer, Bool };

/// One row of the loader's table.
struct ConfigKey {
  std::string section;  ///< dotted TOML table path: "sim.motor"
  std::string key;
  ConfigType type;
  double min, max;  ///< inclusive; Bool: 0, 1
  std::string unit;
  std::string doc;
  std::function<double(const RunConfig&)> get;
  std::function<void(RunConfig&, double)> set;  ///< value already checked
};

/// A row for a field of RunConfig, reached by accessor (RunConfig&) -> T&.
template <typename Accessor>
ConfigKey config_key(const char* section, const char* key, double min, double max, const char* unit,
                     const char* doc, Accessor field) {
  using T = std::decay_t<decltype(field(std::declval<RunConfig&>()))>;
  ConfigKey k;
  k.section = section;
  k.key = key;
  k.type = std::is_same_v<T, bool> ? ConfigType::Bool
           : std::is_integral_v<T> ? ConfigType::Integer
                                   : ConfigType::Real;
  k.min = min;
  k.max = max;
  k.unit = unit;
  k.doc = doc;
  k.get = [field](const RunConfig& c) { return static_cast<double>(field(const_cast<RunConfig&>(c))); };
  k.set = [field](RunConfig& c, double v) { field(c) = static_cast<T>(v); };
  return k;
}

/// One row: section, key, min, max, unit, doc, and the field's path in RunConfig.
#define HTETRO_CONFIG_KEY(SECTION, KEY, MIN, MAX, UNIT, DOC, FIELD) \
  ::htetro::host::config_key(                                       \
      SECTION, KEY, MIN, MAX, UNIT, DOC, [](::htetro::host::RunConfig & c) -> auto& { return c.FIELD; })

/// The table: every key a config file may set, in print order.
const std::vector<ConfigKey>& config_keys();

/// The defaults of `profile` ("default", "ideal"; see profile_by_name).
/// false for an unknown profile.
bool config_for_profile(const std::string& profile, RunConfig* out);

/// Parses a config file over the defaults of its `profile` (or of
/// `base_profile` when the file names none). false with *error = one line
/// "path:line: key: what" on any problem.
bool load_config_file(const std::string& path, const std::string& base_profile, RunConfig* out,
                      std::string* error);
/// The same for TOML text (name: what errors call the file).
bool load_config_text(const std::string& text, const std::string& name, const std::string& base_profile,
                      RunConfig* out, std::string* error);

/// `htetro track --config FILE`: *fusion from FILE's [fusion] section (over
/// the default profile), keeping the odometry std devs already in *fusion
/// when keep_odom and the localiser's when keep_pose (given on the command
/// line). Keys FILE sets in other sections do not apply to track: one notice
/// line on `notices`, starting with `command` (the command the user typed,
/// e.g. "htetro track" or "htetro sim --sil"), names them. false with
/// *error = "path:line: key: what".
bool apply_fusion_config(const std::string& path, bool keep_odom, bool keep_pose, FusionConfig* fusion,
                         const std::string& command, std::ostream& notices, std::string* error);

/// c as a commented TOML file: every key with its unit, range and doc;
/// loading it back gives c again (values printed round-trip exact).
void print_config(std::ostream& out, const RunConfig& c);

}  // namespace htetro::host
