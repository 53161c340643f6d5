// The config-file loader: a table of rows (config_keys) and the TOML walk
// that checks a file against it. See htetro_host/config_file.hpp for the
// format and for how to add a key.
#include "htetro_host/config_file.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "htetro/link/param_table.hpp"

namespace htetro::host {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// The [robot] rows: the writable `robot` rows of the parameter list (the
// geometry is read-only on the firmware, so a simulation cannot change it).
#define HTETRO_CFG_IF_WRITABLE_true(...) __VA_ARGS__
#define HTETRO_CFG_IF_WRITABLE_false(...)
#define HTETRO_X(KIND, E, ID, N, U, MN, MX, DEF, W, I, F, S, DOC) \
  HTETRO_PARAM_IF_ROBOT_##KIND(                                   \
      HTETRO_CFG_IF_WRITABLE_##W(HTETRO_CONFIG_KEY("robot", #N, MN, MX, U, DOC, robot.N), ))

std::vector<ConfigKey> make_keys() {
  return {
      // clang-format off
      // --- [sim]: rates and the seed ---
      HTETRO_CONFIG_KEY("sim", "physics_dt", 1e-5, 0.01, "s", "plant integration step", sim.physics_dt),
      HTETRO_CONFIG_KEY("sim", "firmware_rate_hz", 1.0, 1000.0, "Hz", "module-controller (layer 2) rate", sim.firmware_rate_hz),
      HTETRO_CONFIG_KEY("sim", "seed", 0.0, 9.2e18, "-", "PRNG seed: same seed, same run", sim.seed),
      // --- [sim.motor]: the RoboClaw velocity loop ---
      HTETRO_CONFIG_KEY("sim.motor", "time_constant", 0.0, 1.0, "s", "first-order lag of the velocity loop; 0 = instant", sim.motor.time_constant),
      HTETRO_CONFIG_KEY("sim.motor", "rate_max", 0.1, 100.0, "rad/s", "|wheel rate| the motor can reach", sim.motor.rate_max),
      HTETRO_CONFIG_KEY("sim.motor", "accel_max", 0.0, 1e4, "rad/s^2", "|wheel acceleration| limit; 0 = unlimited", sim.motor.accel_max),
      HTETRO_CONFIG_KEY("sim.motor", "battery_sag", 0.0, 1.0, "1/min", "battery sag: rate_max falls by this fraction per minute", sim.motor.battery_sag),
      // --- [sim.encoder]: the absolute steering encoders ---
      HTETRO_CONFIG_KEY("sim.encoder", "bits", 0.0, 16.0, "bits", "resolution; 0 = no quantisation", sim.encoder.bits),
      HTETRO_CONFIG_KEY("sim.encoder", "noise_sigma", 0.0, 0.5, "rad", "white noise per reading", sim.encoder.noise_sigma),
      HTETRO_CONFIG_KEY("sim.encoder", "nonlinearity_amp", 0.0, 0.5, "rad", "once-per-turn error amplitude A", sim.encoder.nonlinearity_amp),
      HTETRO_CONFIG_KEY("sim.encoder", "nonlinearity_phase_0", -kTwoPi, kTwoPi, "rad", "module 0: reading = beta + A sin(beta + phase)", sim.encoder.nonlinearity_phase[0]),
      HTETRO_CONFIG_KEY("sim.encoder", "nonlinearity_phase_1", -kTwoPi, kTwoPi, "rad", "module 1's phase", sim.encoder.nonlinearity_phase[1]),
      HTETRO_CONFIG_KEY("sim.encoder", "nonlinearity_phase_2", -kTwoPi, kTwoPi, "rad", "module 2's phase", sim.encoder.nonlinearity_phase[2]),
      HTETRO_CONFIG_KEY("sim.encoder", "nonlinearity_phase_3", -kTwoPi, kTwoPi, "rad", "module 3's phase", sim.encoder.nonlinearity_phase[3]),
      HTETRO_CONFIG_KEY("sim.encoder", "mount_offset_0", -M_PI, M_PI, "rad", "module 0: encoder zero against the module's true zero", sim.encoder.mount_offset[0]),
      HTETRO_CONFIG_KEY("sim.encoder", "mount_offset_1", -M_PI, M_PI, "rad", "module 1's mounting offset", sim.encoder.mount_offset[1]),
      HTETRO_CONFIG_KEY("sim.encoder", "mount_offset_2", -M_PI, M_PI, "rad", "module 2's mounting offset", sim.encoder.mount_offset[2]),
      HTETRO_CONFIG_KEY("sim.encoder", "mount_offset_3", -M_PI, M_PI, "rad", "module 3's mounting offset", sim.encoder.mount_offset[3]),
      HTETRO_CONFIG_KEY("sim.encoder", "calibrate", 0.0, 1.0, "bool", "run the steering calibration at boot (modules at beta = 0)", sim.encoder.calibrate),
      // --- [sim.pose]: the LIDAR/SLAM pose sensor ---
      HTETRO_CONFIG_KEY("sim.pose", "rate_hz", 0.1, 1000.0, "Hz", "pose rate (layer 1 runs at it)", sim.pose.rate_hz),
      HTETRO_CONFIG_KEY("sim.pose", "latency", 0.0, 1.0, "s", "age of a pose when it arrives", sim.pose.latency),
      HTETRO_CONFIG_KEY("sim.pose", "noise_xy_sigma", 0.0, 1.0, "m", "position noise per axis", sim.pose.noise_xy_sigma),
      HTETRO_CONFIG_KEY("sim.pose", "noise_theta_sigma", 0.0, 1.0, "rad", "heading noise", sim.pose.noise_theta_sigma),
      HTETRO_CONFIG_KEY("sim.pose", "jump_rate", 0.0, 100.0, "1/s", "localiser jumps per second (Poisson); 0 = none", sim.pose.jump_rate),
      HTETRO_CONFIG_KEY("sim.pose", "jump_xy_sigma", 0.0, 10.0, "m", "jump size per axis", sim.pose.jump_xy_sigma),
      HTETRO_CONFIG_KEY("sim.pose", "jump_theta_sigma", 0.0, 3.2, "rad", "jump size in heading", sim.pose.jump_theta_sigma),
      HTETRO_CONFIG_KEY("sim.pose", "jump_decay", 0.0, 100.0, "s", "time constant of a jump's exponential decay; 0 = one sample", sim.pose.jump_decay),
      HTETRO_CONFIG_KEY("sim.pose", "dropout_rate", 0.0, 100.0, "1/s", "dropouts per second (Poisson); 0 = none", sim.pose.dropout_rate),
      HTETRO_CONFIG_KEY("sim.pose", "dropout_duration", 0.0, 100.0, "s", "no pose sampled within this of a dropout's start arrives", sim.pose.dropout_duration),
      // --- [sim.traction]: wheel-floor contact ---
      HTETRO_CONFIG_KEY("sim.traction", "factor_0", 0.0, 1.5, "-", "module 0: ground speed / wheel rim speed", sim.traction.factor[0]),
      HTETRO_CONFIG_KEY("sim.traction", "factor_1", 0.0, 1.5, "-", "module 1's traction factor", sim.traction.factor[1]),
      HTETRO_CONFIG_KEY("sim.traction", "factor_2", 0.0, 1.5, "-", "module 2's traction factor", sim.traction.factor[2]),
      HTETRO_CONFIG_KEY("sim.traction", "factor_3", 0.0, 1.5, "-", "module 3's traction factor", sim.traction.factor[3]),
      HTETRO_CONFIG_KEY("sim.traction", "slip_noise", 0.0, 1.0, "-", "relative sigma of the time-correlated traction noise", sim.traction.slip_noise),
      HTETRO_CONFIG_KEY("sim.traction", "slip_noise_time", 0.001, 100.0, "s", "correlation time of the traction noise", sim.traction.slip_noise_time),
      HTETRO_CONFIG_KEY("sim.traction", "mu", 0.0, 5.0, "-", "friction coefficient: a module slides past mu * normal_force; 0 = no limit", sim.traction.mu),
      HTETRO_CONFIG_KEY("sim.traction", "normal_force", 0.0, 1e4, "N", "load on one module", sim.traction.normal_force),
      HTETRO_CONFIG_KEY("sim.traction", "contact_damping", 1e-3, 1e6, "N s/m", "contact force per m/s of slip below the limit", sim.traction.contact_damping),
      // --- [sim.geometry]: the true robot against the controller's parameters ---
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_scale_0", 0.5, 1.5, "-", "module 0: true wheel radius / nominal", sim.geometry.wheel_radius_scale[0]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_scale_1", 0.5, 1.5, "-", "module 1's wheel radius scale", sim.geometry.wheel_radius_scale[1]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_scale_2", 0.5, 1.5, "-", "module 2's wheel radius scale", sim.geometry.wheel_radius_scale[2]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_scale_3", 0.5, 1.5, "-", "module 3's wheel radius scale", sim.geometry.wheel_radius_scale[3]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_lr_0", -0.5, 0.5, "-", "module 0: (r_right - r_left) / r", sim.geometry.wheel_radius_lr[0]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_lr_1", -0.5, 0.5, "-", "module 1's right-left radius difference", sim.geometry.wheel_radius_lr[1]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_lr_2", -0.5, 0.5, "-", "module 2's right-left radius difference", sim.geometry.wheel_radius_lr[2]),
      HTETRO_CONFIG_KEY("sim.geometry", "wheel_radius_lr_3", -0.5, 0.5, "-", "module 3's right-left radius difference", sim.geometry.wheel_radius_lr[3]),
      HTETRO_CONFIG_KEY("sim.geometry", "block_side_scale", 0.5, 1.5, "-", "true block side / nominal", sim.geometry.block_side_scale),
      // --- [sim.hinge] ---
      HTETRO_CONFIG_KEY("sim.hinge", "play", 0.0, 0.1, "rad", "free angle of a locked hinge either side of its lock angle", sim.hinge.play),
      // --- [tracker]: TrackerConfig ---
      HTETRO_CONFIG_KEY("tracker", "speed_max", 0.001, 2.0, "m/s", "cruise speed along a segment", tracker.speed_max),
      HTETRO_CONFIG_KEY("tracker", "accel_max", 0.001, 10.0, "m/s^2", "along-segment acceleration", tracker.accel_max),
      HTETRO_CONFIG_KEY("tracker", "yaw_rate_max", 0.001, 5.0, "rad/s", "orientation profile rate", tracker.yaw_rate_max),
      HTETRO_CONFIG_KEY("tracker", "yaw_accel_max", 0.001, 20.0, "rad/s^2", "orientation profile acceleration", tracker.yaw_accel_max),
      HTETRO_CONFIG_KEY("tracker", "k_pos", 0.0, 20.0, "1/s", "position feedback gain", tracker.k_pos),
      HTETRO_CONFIG_KEY("tracker", "feedback_speed_max", 0.0, 2.0, "m/s", "cap on the fed-back velocity", tracker.feedback_speed_max),
      HTETRO_CONFIG_KEY("tracker", "position_tolerance", 1e-4, 1.0, "m", "waypoint reached: |p - p_wp| below", tracker.position_tolerance),
      HTETRO_CONFIG_KEY("tracker", "heading_tolerance", 1e-4, 1.0, "rad", "and |theta - theta_wp| below", tracker.heading_tolerance),
      HTETRO_CONFIG_KEY("tracker", "hold_radius", 0.0, 1.0, "m", "in Settle, no translation fed back inside this", tracker.hold_radius),
      HTETRO_CONFIG_KEY("tracker", "align_tolerance", 1e-4, 1.5, "rad", "modules aligned: |beta_d - beta| below", tracker.align_tolerance),
      HTETRO_CONFIG_KEY("tracker", "icr_align_tolerance", 1e-4, 1.5, "rad", "the segment tracker's with the ICR-path transients", tracker.icr_align_tolerance),
      HTETRO_CONFIG_KEY("tracker", "align_speed", 0.0, 0.5, "m/s", "module creep speed while aligning", tracker.align_speed),
      HTETRO_CONFIG_KEY("tracker", "align_timeout", 0.0, 60.0, "s", "give up aligning after", tracker.align_timeout),
      HTETRO_CONFIG_KEY("tracker", "align_settle_time", 0.0, 5.0, "s", "only telemetry this long after Align began counts", tracker.align_settle_time),
      HTETRO_CONFIG_KEY("tracker", "predict_latency", 0.0, 1.0, "bool", "predict the pose over its latency", tracker.predict_latency),
      HTETRO_CONFIG_KEY("tracker", "pose_filter_gain", 0.001, 1.0, "-", "pose filter gain g; 1 = raw poses", tracker.pose_filter_gain),
      HTETRO_CONFIG_KEY("tracker", "follower", 0.0, 1.0, "-", "0 = segment tracker (the paper: stop and align at every waypoint), 1 = continuous follower (blended corners)", tracker.follower),
      HTETRO_CONFIG_KEY("tracker", "corner_radius", 0.0, 5.0, "m", "continuous follower: largest corner arc radius", tracker.corner_radius),
      HTETRO_CONFIG_KEY("tracker", "corner_tolerance", 0.0, 5.0, "m", "continuous follower: largest distance the path passes a corner's waypoint at", tracker.corner_tolerance),
      HTETRO_CONFIG_KEY("tracker", "lateral_accel_max", 0.01, 10.0, "m/s^2", "continuous follower: lateral acceleration limit", tracker.lateral_accel_max),
      HTETRO_CONFIG_KEY("tracker", "limit_margin", 0.05, 1.0, "-", "continuous follower: fraction of the steering and wheel-rate limits the path may use", tracker.limit_margin),
      HTETRO_CONFIG_KEY("tracker", "cruise_speed", 0.0, 2.0, "m/s", "continuous follower: cruise speed, 0 = as fast as the limits allow (limit_margin of the wheel rate)", tracker.cruise_speed),
      // --- [fusion]: FusionConfig, the pose estimator's per-source standard deviations ---
      HTETRO_CONFIG_KEY("fusion", "odom_xy_std", 1e-6, 10.0, "m/sqrt(m)", "odometry position error growth per sqrt(metre travelled)", fusion.odom_xy_std),
      HTETRO_CONFIG_KEY("fusion", "odom_theta_std", 1e-6, 3.2, "rad/sqrt(m+rad)", "odometry heading error growth per sqrt(metre travelled + radian turned)", fusion.odom_theta_std),
      HTETRO_CONFIG_KEY("fusion", "pose_xy_std", 1e-6, 10.0, "m", "localiser position noise per axis", fusion.pose_xy_std),
      HTETRO_CONFIG_KEY("fusion", "pose_theta_std", 1e-6, 3.2, "rad", "localiser heading noise", fusion.pose_theta_std),
      HTETRO_CONFIG_KEY("fusion", "start_xy_std", 1e-6, 100.0, "m", "uncertainty of the start pose per axis", fusion.start_xy_std),
      HTETRO_CONFIG_KEY("fusion", "start_theta_std", 1e-6, 3.2, "rad", "uncertainty of the start heading", fusion.start_theta_std),
      HTETRO_CONFIG_KEY("fusion", "gate_sigma", 0.0, 100.0, "sigma", "refuse a fix further than this many sigma from the prediction; 0 = no gate", fusion.gate_sigma),
      HTETRO_CONFIG_KEY("fusion", "gate_reset", 1.0, 1000.0, "fixes", "accept a fix after this many refusals in a row", fusion.gate_reset),
      HTETRO_CONFIG_KEY("fusion", "history", 0.1, 10.0, "s", "odometry kept for replaying from a late fix; older fixes are refused", fusion.history),
      HTETRO_CONFIG_KEY("fusion", "dead_reckoning_max", 0.0, 60.0, "s", "fused poses go on this long after the last accepted fix", fusion.dead_reckoning_max),
      // --- [robot]: RobotParams (htetro/param_list.hpp) ---
      HTETRO_PARAM_LIST(HTETRO_X)
      // clang-format on
  };
}
#undef HTETRO_X

/// Shortest text that reads back as exactly v, and as a TOML float.
std::string real_text(double v) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, v);
  std::string s(b, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// "[min, max]" of a row (integers as integers).
std::string range_text(const ConfigKey& k, const char* sep) {
  if (k.type == ConfigType::Integer) {
    return std::to_string(static_cast<long long>(k.min)) + sep +
           std::to_string(static_cast<long long>(k.max));
  }
  return real_text(k.min) + sep + real_text(k.max);
}

std::string where(const std::string& name, const toml::source_region& r) {
  return name + ":" + std::to_string(r.begin.line) + ": ";
}

struct Walker {
  const std::string& name;
  RunConfig* out;
  std::string* error;
  std::map<std::pair<std::string, std::string>, const ConfigKey*> rows;
  std::set<std::string> sections;  ///< every section and each of its prefixes

  bool fail(const toml::source_region& r, const std::string& key, const std::string& what) {
    *error = where(name, r) + key + ": " + what;
    return false;
  }

  bool value(const ConfigKey& k, const std::string& full, const toml::node& v) {
    double d = 0.0;
    if (k.type == ConfigType::Bool) {
      if (!v.is_boolean()) return fail(v.source(), full, "needs true or false");
      d = v.as_boolean()->get() ? 1.0 : 0.0;
    } else if (k.type == ConfigType::Integer) {
      if (!v.is_integer()) return fail(v.source(), full, "needs an integer");
      const int64_t i = v.as_integer()->get();
      if (static_cast<double>(i) < k.min || static_cast<double>(i) > k.max) {
        return fail(v.source(), full, std::to_string(i) + " is outside [" + range_text(k, ", ") + "]");
      }
      k.set(*out, static_cast<double>(i));
      if (k.key == "seed") out->sim.seed = static_cast<uint64_t>(i);  // exact past 2^53
      return true;
    } else {
      if (!v.is_number()) return fail(v.source(), full, "needs a number");
      d = v.is_integer() ? static_cast<double>(v.as_integer()->get()) : v.as_floating_point()->get();
    }
    if (!(d >= k.min && d <= k.max)) {
      return fail(v.source(), full,
                  real_text(d) + " is outside [" + real_text(k.min) + ", " + real_text(k.max) + "]" +
                      (k.unit.empty() || k.unit == "-" || k.unit == "bool" ? "" : " " + k.unit));
    }
    k.set(*out, d);
    return true;
  }

  bool table(const toml::table& t, const std::string& section) {
    for (auto&& [key, node] : t) {
      const std::string k(key.str());
      const std::string full = section.empty() ? k : section + "." + k;
      if (section.empty() && k == "profile") continue;  // read first, by load_config_text
      if (node.is_table()) {
        if (!sections.count(full)) return fail(key.source(), full, "unknown section [" + full + "]");
        if (!table(*node.as_table(), full)) return false;
        continue;
      }
      const auto it = rows.find({section, k});
      if (it == rows.end()) return fail(key.source(), full, "unknown key (htetro config lists them)");
      if (!value(*it->second, full, node)) return false;
    }
    return true;
  }
};

}  // namespace

const std::vector<ConfigKey>& config_keys() {
  static const std::vector<ConfigKey> keys = make_keys();
  return keys;
}

bool config_for_profile(const std::string& profile, RunConfig* out) {
  bool ok = false;
  RunConfig c;
  c.sim = profile_by_name(profile, &ok);
  if (!ok) return false;
  c.profile = profile;
  *out = c;
  return true;
}

bool load_config_text(const std::string& text, const std::string& name, const std::string& base_profile,
                      RunConfig* out, std::string* error) {
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    *error = where(name, e.source()) + "not TOML: " + std::string(e.description());
    return false;
  }
  std::string profile = base_profile;
  if (const toml::node* p = doc.get("profile")) {
    if (!p->is_string()) return *error = where(name, p->source()) + "profile: needs a string", false;
    profile = p->as_string()->get();
  }
  RunConfig c;
  if (!config_for_profile(profile, &c)) {
    const toml::node* p = doc.get("profile");
    *error = (p ? where(name, p->source()) : name + ":0: ") + "profile: unknown profile '" + profile + "' (" +
             profile_names() + ")";
    return false;
  }
  Walker w{name, &c, error, {}, {}};
  for (const ConfigKey& k : config_keys()) {
    w.rows[{k.section, k.key}] = &k;
    for (size_t dot = k.section.find('.'); dot != std::string::npos; dot = k.section.find('.', dot + 1)) {
      w.sections.insert(k.section.substr(0, dot));  // "sim" of "sim.motor"
    }
    w.sections.insert(k.section);
  }
  if (!w.table(doc, "")) return false;
  *out = c;
  return true;
}

bool load_config_file(const std::string& path, const std::string& base_profile, RunConfig* out,
                      std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return *error = path + ":0: cannot read the config file", false;
  std::ostringstream s;
  s << f.rdbuf();
  return load_config_text(s.str(), path, base_profile, out, error);
}

bool apply_fusion_config(const std::string& path, bool keep_odom, bool keep_pose, FusionConfig* fusion,
                         const std::string& command, std::ostream& notices, std::string* error) {
  RunConfig c, defaults;
  if (!load_config_file(path, "default", &c, error)) return false;
  config_for_profile(c.profile, &defaults);
  std::string ignored;
  for (const ConfigKey& k : config_keys()) {
    if (k.section != "fusion" && k.get(c) != k.get(defaults)) ignored += " " + k.section + "." + k.key;
  }
  if (!ignored.empty())
    notices << command << ": " << path << ": only [fusion] applies to track; ignored:" << ignored << '\n';
  FusionConfig f = c.fusion;
  if (keep_odom) {
    f.odom_xy_std = fusion->odom_xy_std;
    f.odom_theta_std = fusion->odom_theta_std;
  }
  if (keep_pose) {
    f.pose_xy_std = fusion->pose_xy_std;
    f.pose_theta_std = fusion->pose_theta_std;
  }
  *fusion = f;
  return true;
}

void print_config(std::ostream& out, const RunConfig& c) {
  out << "# hTetro run configuration (htetro config). SI units, radians; every key is optional.\n"
         "# A file starts from its profile (default|ideal|hardware) and overrides the keys it lists.\n"
         "profile = \""
      << c.profile << "\"\n";
  std::string section;
  for (const ConfigKey& k : config_keys()) {
    if (k.section != section) {
      section = k.section;
      out << "\n[" << section << "]\n";
    }
    const double v = k.get(c);
    std::string text;
    if (k.type == ConfigType::Bool) {
      text = v != 0.0 ? "true" : "false";
    } else if (k.type == ConfigType::Integer) {
      text = k.key == "seed" && k.section == "sim" ? std::to_string(c.sim.seed)
                                                   : std::to_string(static_cast<long long>(v));
    } else {
      text = real_text(v);
    }
    out << "# " << k.doc;
    if (k.type != ConfigType::Bool) {
      out << " [" << k.unit << "], " << range_text(k, " .. ");
    }
    out << '\n' << k.key << " = " << text << '\n';
  }
}

}  // namespace htetro::host
