#include "tako/fluid/Gusts.h"

#include "TestEnvironments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tako::fluid {
namespace {

// Gust statistics over a long run. For an OU process with time scale τ observed for
// T, the effective number of independent samples is T/(2τ) (Bartlett), which sets
// the standard errors below; each bound is about four of them.
TEST(Gusts, StatisticsMatchTheEnvironment) {
  const auto def = test::shippedDef("flat-field");
  const double sigma = def.wind.gust.amplitudeFraction, tau = def.wind.gust.timeScaleS;
  const double dt = 0.01, durationS = 20000.0;
  GustModel gusts(def.wind, Rng(42));
  const std::size_t n = static_cast<std::size_t>(durationS / dt);
  std::vector<double> g(n);
  for (std::size_t i = 0; i < n; ++i) {
    gusts.step(dt);
    g[i] = gusts.speedFactor() - 1.0;
  }
  double mean = 0.0;
  for (double x : g) mean += x;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (double x : g) var += (x - mean) * (x - mean);
  var /= static_cast<double>(n);
  const double nEff = durationS / (2.0 * tau);  // 2500
  // Mean: standard error σ/√nEff = 0.002.
  EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(nEff));
  // Standard deviation: the relative standard error of s² is 1/√nEff, of s half that (1 %).
  EXPECT_NEAR(std::sqrt(var), sigma, 4.0 * sigma / (2.0 * std::sqrt(nEff)));
  // Time scale: the autocorrelation at lag τ is e^(−1) ≈ 0.368; its standard error ≈ 1/√nEff = 0.02.
  const std::size_t lag = static_cast<std::size_t>(tau / dt);
  double cov = 0.0;
  for (std::size_t i = 0; i + lag < n; ++i) cov += (g[i] - mean) * (g[i + lag] - mean);
  cov /= static_cast<double>(n - lag);
  EXPECT_NEAR(cov / var, std::exp(-1.0), 4.0 / std::sqrt(nEff));
}

TEST(Gusts, TurbulenceIntensityMatches) {
  WindDef wind;
  wind.turbulence.intensity = 0.08;
  wind.turbulence.timeScaleS = 1.0;
  GustModel gusts(wind, Rng(3));
  const double dt = 0.01;
  const int n = 1000000;  // 10000 s, nEff = 5000
  double sum2 = 0.0;
  for (int i = 0; i < n; ++i) {
    gusts.step(dt);
    sum2 += gusts.crossFraction() * gusts.crossFraction();
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.08, 4.0 * 0.08 / (2.0 * std::sqrt(5000.0)));  // 4 standard errors, as above
  EXPECT_DOUBLE_EQ(gusts.speedFactor(), 1.0);  // no along-wind gusts asked for
}

TEST(Gusts, SameSeedSameSequenceDifferentSeedDifferent) {
  const auto def = test::shippedDef("coast");
  GustModel a(def.wind, Rng(9)), b(def.wind, Rng(9)), c(def.wind, Rng(10));
  for (int i = 0; i < 1000; ++i) {
    a.step(0.01);
    b.step(0.01);
    c.step(0.01);
  }
  EXPECT_EQ(a.speedFactor(), b.speedFactor());
  EXPECT_EQ(a.crossFraction(), b.crossFraction());
  EXPECT_NE(a.speedFactor(), c.speedFactor());
}

TEST(Gusts, LogLawProfile) {
  // At the reference height the factor is 1 by definition; 0 at the ground; monotonic.
  EXPECT_DOUBLE_EQ(logLawFactor(10.0, 10.0, 0.03), 1.0);
  EXPECT_DOUBLE_EQ(logLawFactor(0.0, 10.0, 0.03), 0.0);
  EXPECT_DOUBLE_EQ(logLawFactor(-1.0, 10.0, 0.03), 0.0);
  EXPECT_LT(logLawFactor(5.0, 10.0, 0.03), logLawFactor(6.0, 10.0, 0.03));
  // ln((20 + z0)/z0)/ln((10 + z0)/z0) for z0 = 0.03.
  EXPECT_NEAR(logLawFactor(20.0, 10.0, 0.03), std::log(20.03 / 0.03) / std::log(10.03 / 0.03), 1e-15);
}

TEST(ProfileWind, MeanWindFollowsTheLogLawOverTerrain) {
  WindDef wind;
  wind.speedMps = 6.0;
  wind.directionDeg = 90.0;
  ProfileWind pw(wind, Heightfield::flat(-50, -50, 100, 100, 1.0, 2.0), Rng(1));
  const Vec3 v = pw.velocityAt(Vec3(0, 12.0, 0));  // 10 m above the 2 m ground
  EXPECT_NEAR(v.z(), 6.0, 1e-12);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_EQ(pw.velocityAt(Vec3(0, 1.0, 0)), Vec3::Zero());
  pw.setWind(3.0, 0.0);
  EXPECT_NEAR(pw.velocityAt(Vec3(0, 12.0, 0)).x(), 3.0, 1e-12);
}

}  // namespace
}  // namespace tako::fluid
