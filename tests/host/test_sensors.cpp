#include <gtest/gtest.h>

#include <cmath>

#include "../support/tolerances.hpp"
#include "htetro_sim/sensors.hpp"

using namespace htetro::host;

TEST(SteeringEncoder, QuantisesToTwelveBits) {
  EncoderConfig c;
  c.noise_sigma = 0.0;
  c.nonlinearity_amp = 0.0;
  SteeringEncoder e(c, 0, 1);
  const double lsb = 2 * M_PI / 4096;
  for (double b = -3.0; b < 3.0; b += 0.0123) {
    const double r = e.read(b);
    EXPECT_NEAR(r / lsb, std::round(r / lsb), htetro_test::kDoubleAccumulated);
    EXPECT_LE(std::fabs(r - b), lsb / 2 + 1e-12);
  }
}

TEST(SteeringEncoder, OncePerTurnNonlinearityHasItsAmplitudeAndPhase) {
  EncoderConfig c;
  c.noise_sigma = 0.0;
  c.bits = 0;
  SteeringEncoder e0(c, 0, 1), e1(c, 1, 1);
  double peak = 0;
  for (double b = -M_PI; b < M_PI; b += 0.001)
    peak = std::max(peak, std::fabs(htetro::sm::wrap_pi(e0.read(b) - b)));
  EXPECT_NEAR(peak, c.nonlinearity_amp, 1e-5);
  EXPECT_GE(c.nonlinearity_amp, 2.0 * M_PI / 180);  // issue 3: >= 2 deg
  // Module 2's phase is shifted by 90 deg: at beta = 0 its error is A sin(pi/2).
  EXPECT_NEAR(e1.read(0.0), c.nonlinearity_amp, htetro_test::kDoubleAccumulated);
  EXPECT_NEAR(e0.read(0.0), 0.0, htetro_test::kDoubleAccumulated);
}

TEST(SteeringEncoder, NoiseHasItsSigma) {
  EncoderConfig c;
  c.bits = 0;
  c.nonlinearity_amp = 0.0;
  SteeringEncoder e(c, 2, 3);
  double s2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) s2 += std::pow(e.read(0.5) - 0.5, 2);
  EXPECT_NEAR(std::sqrt(s2 / n), c.noise_sigma, 0.05 * c.noise_sigma);
  EXPECT_GE(c.noise_sigma, 0.1 * M_PI / 180);
}

TEST(PoseSensor, DeliversAtItsRateWithItsLatency) {
  PoseSensorConfig c;  // 10 Hz, 50 ms
  c.noise_xy_sigma = 0.0;
  c.noise_theta_sigma = 0.0;
  PoseSensor s(c, 1);
  int arrivals = 0;
  for (int k = 0; k <= 1000; ++k) {  // 1 s at 1 ms; truth x = t
    const double t = k * 0.001;
    s.update(t, Pose2{t, 0.0, 0.0});
    if (auto m = s.take()) {
      ++arrivals;
      EXPECT_NEAR(t - m->stamp, 0.05, htetro_test::kDoubleAccumulated);
      EXPECT_NEAR(m->pose.x, m->stamp, htetro_test::kDoubleAccumulated);  // the pose of the stamp time
    }
  }
  EXPECT_EQ(arrivals, 10);  // stamps 0.0 .. 0.9 arrive by t = 0.95
}

TEST(PoseSensor, DefaultNoiseMeetsTheIssueMinimum) {
  const PoseSensorConfig c;
  EXPECT_GE(c.noise_xy_sigma, 0.01);
  EXPECT_GE(c.noise_theta_sigma, 0.5 * M_PI / 180 - 1e-9);
  EXPECT_GE(c.latency, 0.05);
  EXPECT_GE(MotorConfig{}.time_constant, 0.05);
}
