// htetro-demo: prints, for all seven shapes, the steering angles, signed
// radii, module speeds and wheel rates that the core computes for one ICR.
//
//   htetro-demo ICR_X ICR_Y [OMEGA]
//     ICR_X, ICR_Y  ICR position in the body frame F_b [m]
//     OMEGA         body yaw rate [rad/s], default 0.2
// Exit status: 0 on success, 2 on bad arguments.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <htetro/htetro.hpp>

namespace {

bool parse_number(const char* text, const char* what, double* out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno != 0 || !std::isfinite(v)) {
    std::fprintf(stderr, "htetro-demo: %s: '%s' is not a finite number\n", what, text);
    return false;
  }
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    std::fprintf(stderr, "usage: htetro-demo ICR_X ICR_Y [OMEGA]   (metres, metres, rad/s)\n");
    return 2;
  }
  double x = 0, y = 0, omega = 0.2;
  if (!parse_number(argv[1], "ICR_X", &x) || !parse_number(argv[2], "ICR_Y", &y)) return 2;
  if (argc == 4 && !parse_number(argv[3], "OMEGA", &omega)) return 2;
  if (std::fabs(x) > 1e4 || std::fabs(y) > 1e4 || std::fabs(omega) > 10) {
    std::fprintf(stderr, "htetro-demo: ICR beyond 1e4 m or |OMEGA| above 10 rad/s\n");
    return 2;
  }

  const htetro::RobotParams<double> p;
  const auto twist = htetro::twist_from_icr_point(htetro::Vec2<double>{x, y}, omega);
  std::printf("ICR (%.3f, %.3f) m, omega %.3f rad/s -> body twist vx %.4f m/s, vy %.4f m/s\n", x, y, omega,
              twist.vx, twist.vy);
  std::printf("block side %.3f m, wheel radius %.3f m, d %.3f m, wheel limit %.1f rad/s\n\n", p.block_side,
              p.wheel_radius, p.wheel_to_centre, p.wheel_rate_max);
  for (uint8_t s = 0; s < htetro::kShapeCount; ++s) {
    const auto shape = static_cast<htetro::Shape>(s);
    const auto g = htetro::shape_geometry<double>(shape, p.block_side);
    double v[4], zero[4] = {0, 0, 0, 0}, beta_d[4], radius[4];
    for (int i = 0; i < 4; ++i) {
      const auto t = htetro::module_target(twist, g.axis[i], g.alpha[i], 0.0, p.speed_epsilon);
      beta_d[i] = t.beta_d;
      v[i] = t.speed;
      radius[i] = htetro::signed_radius(g.axis[i], t.beta_d + g.alpha[i], htetro::Vec2<double>{x, y});
    }
    const auto w = htetro::constrained_wheel_rates(v, zero, omega, p);
    std::printf("shape %c  (propulsion scale %.3f)\n", htetro::shape_letter(shape), w.propulsion_scale);
    std::printf(
        "  module  axis x [m]  axis y [m]  beta_d [deg]  r_i [m]  v_i [m/s]  wL [rad/s]  wR [rad/s]\n");
    for (int i = 0; i < 4; ++i) {
      std::printf("  %d       %7.3f     %7.3f     %8.2f     %7.3f  %8.4f   %8.3f    %8.3f\n", i + 1,
                  g.axis[i].x, g.axis[i].y, beta_d[i] * 180 / M_PI, radius[i], v[i] * w.propulsion_scale,
                  w.left[i], w.right[i]);
    }
  }
  return 0;
}
