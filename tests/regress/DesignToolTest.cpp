// tako-design: the oscillation fit on series whose answer is known, the design fields
// on a real kite file, and the real tool on the rectangle kite against the
// steady-flight scenario's golden values and a bridle sweep's expected trend.

#include "Analysis.h"

#include "tako/core/Json.h"
#include "tako/regress/Support.h"

#include <gtest/gtest.h>

#include "support/RunProgram.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace tako;
using tako::json::Json;

namespace {

using Output = tako::test::ProgramOutput;

Output runDesign(const std::string& args) { return tako::test::runProgram(TAKO_DESIGN_EXE, args); }

// A damped oscillation x(t) = 1 + A e^(−ζωt) sin(ω_d t), sampled like a design run's trace.
void dampedSine(double frequencyHz, double zeta, double amplitude, std::vector<double>& t, std::vector<double>& x) {
  const double w = 2.0 * std::numbers::pi * frequencyHz, wd = w * std::sqrt(1.0 - zeta * zeta);
  for (int i = 0; i <= 1200; ++i) {
    t.push_back(i * 0.05);
    x.push_back(1.0 + amplitude * std::exp(-zeta * w * t.back()) * std::sin(wd * t.back()));
  }
}

// Runs tako-design and reads its --json result (null when it failed).
Json designJson(const std::string& args) {
  const fs::path out = fs::temp_directory_path() / ("tako-design-test-" + std::to_string(::getpid()) + ".json");
  Output o = runDesign(args + " --json " + out.string());
  auto doc = json::parseFile(out);
  fs::remove(out);
  return o.exitCode == 0 && doc.ok() ? *doc : Json();
}

}  // namespace

TEST(Oscillation, RecoversFrequencyAndDampingOfADampedSine) {
  std::vector<double> t, x;
  dampedSine(0.5, 0.05, 2.0, t, x);
  const design::Oscillation o = design::analyseOscillation(t, x, 0.0, 1e-3);
  ASSERT_TRUE(o.frequencyHz && o.dampingRatio) << o.peaks;
  // Peaks are read off 20 Hz samples (40 per cycle): the peak time is off by at most
  // half a sample (0.025 s) at each end of a ~30 s fit, 0.2 % of the frequency, and a
  // peak's height by at most 1 − cos(π/40) ≈ 0.3 %, which moves ζ by ~0.003/(2π·n) — so
  // 1 % on the damped frequency and 0.005 on ζ are generous.
  EXPECT_NEAR(*o.frequencyHz, 0.5 * std::sqrt(1.0 - 0.05 * 0.05), 0.005);
  EXPECT_NEAR(*o.dampingRatio, 0.05, 0.005);
  EXPECT_GE(o.peaks, 10);
}

TEST(Oscillation, UndampedGivesZeroAndFlatGivesNone) {
  std::vector<double> t, x;
  dampedSine(0.2, 0.0, 1.0, t, x);
  const design::Oscillation o = design::analyseOscillation(t, x, 0.0, 1e-3);
  ASSERT_TRUE(o.dampingRatio);
  EXPECT_NEAR(*o.dampingRatio, 0.0, 0.005);  // same sampling bound as above
  EXPECT_NEAR(*o.frequencyHz, 0.2, 0.002);
  std::vector<double> flat(t.size(), 3.0);
  const design::Oscillation none = design::analyseOscillation(t, flat, 0.0, 1e-3);
  EXPECT_FALSE(none.frequencyHz);
  EXPECT_EQ(none.peaks, 0);
}

TEST(DesignFields, AspectRatioReshapesAtConstantArea) {
  auto kite = aero::loadKiteFile(fs::path(TAKO_SOURCE_DIR) / "content" / "kites" / "rectangle.json");
  ASSERT_TRUE(kite.ok()) << kite.error().describe();
  const aero::Outline before = aero::outlineOf(*kite);
  ASSERT_TRUE(design::applyField(*kite, "aspect_ratio", 1.0).ok());
  const aero::Outline after = aero::outlineOf(*kite);
  EXPECT_NEAR(aero::effectiveAspectRatio(*kite), 1.0, 1e-12);
  EXPECT_NEAR(after.widthM() * after.heightM(), before.widthM() * before.heightM(), 1e-12);
  // The bridle keeps its place relative to the outline (the same fraction of the chord).
  EXPECT_NEAR(kite->bridleM.y() / after.heightM(), 0.24 / before.heightM(), 1e-12);

  EXPECT_FALSE(design::applyField(*kite, "bridle_y_m", 2.0).ok());
  EXPECT_FALSE(design::applyField(*kite, "youngs_modulus_gpa", 0.0).ok());
  auto unknown = design::applyField(*kite, "wingspan", 1.0);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().describe().find("bridle_y_m"), std::string::npos);  // lists the known fields
}

TEST(DesignTool, RectangleAt6MpsAgreesWithTheSteadyFlightScenario) {
  // The design flight is steady-flight's setup (30 m line, hand at 1.5 m, released 40°
  // up and 10° off the wind) for 60 s instead of 120 s, so its steady values come from
  // 30–60 s rather than 60–120 s. steady-flight's elevation and tension barely move
  // over its second half (std 0.001° and 0.005 N, tests/golden/steady-flight.json), so a
  // settled kite must give the same values to far better than 0.5° and 2 %; those
  // bounds only leave room for a slower settling after a future physics change.
  const Json design = designJson("rectangle --wind 6");
  ASSERT_TRUE(design.is_object()) << "tako-design failed";
  auto golden = json::parseFile(fs::path(TAKO_SOURCE_DIR) / "tests" / "golden" / "steady-flight.json");
  ASSERT_TRUE(golden.ok()) << golden.error().describe();
  const double goldenElevation = (*golden)["metrics"]["kites[0].elevation_mean_deg"].get<double>();
  const double goldenTension = (*golden)["metrics"]["kites[0].tension_mean_N"].get<double>();
  ASSERT_EQ(design["runs"].size(), 1u);
  const Json& run = design["runs"][0];
  EXPECT_TRUE(run["flies"].get<bool>());
  EXPECT_NEAR(run["elevation_deg"].get<double>(), goldenElevation, 0.5);
  EXPECT_NEAR(run["tension_N"].get<double>(), goldenTension, 0.02 * goldenTension);
  EXPECT_DOUBLE_EQ(design["flyable"][0]["min_wind_mps"].get<double>(), 6.0);
}

TEST(DesignTool, BridleTowardTheLeadingEdgeLowersAlphaAndRaisesTheKite) {
  // Expected trend: moving the bridle toward the top (leading) edge makes the kite fly at
  // a smaller angle of attack and a higher line angle. Why: a kite trims where the
  // resultant of lift and drag (at the working point) passes through the bridle, up to
  // the small moment of its weight. The working point sits 0.287 of the chord from the
  // leading edge at small α and moves back to mid-chord at 90° (content/aero/
  // center-of-pressure.csv, docs/aero.md), so a bridle further forward can only be
  // matched by a working point further forward, i.e. a smaller α. For this flat
  // rectangle at these angles (20°–35°, above the lift-to-drag optimum) a smaller α
  // means a higher lift-to-drag ratio, so the line stands more upright: higher elevation.
  // The rectangle's own bridle is at 0.24 m; the sweep puts it 10 cm either side.
  const Json sweep = designJson("rectangle --wind 6 --vary bridle_y_m=0.14:0.34:0.1 -j 2");
  ASSERT_TRUE(sweep.is_object()) << "tako-design failed";
  EXPECT_DOUBLE_EQ(sweep["baseline"].get<double>(), 0.24);
  ASSERT_EQ(sweep["runs"].size(), 3u);
  double lastAlpha = 1e9, lastElevation = -1e9;
  for (const Json& r : sweep["runs"]) {
    ASSERT_TRUE(r["flies"].get<bool>()) << r.dump();
    const double alpha = r["alpha_deg"].get<double>(), elevation = r["elevation_deg"].get<double>();
    // Steps of 10 cm move α by ~10° and elevation by ~7° (measured, docs/design-tool.md);
    // 1° is well above run-to-run noise (α std 0.01° in steady flight) and well below that.
    EXPECT_LT(alpha, lastAlpha - 1.0) << r.dump();
    EXPECT_GT(elevation, lastElevation + 1.0) << r.dump();
    lastAlpha = alpha;
    lastElevation = elevation;
  }
}

TEST(DesignTool, LowestFlyableWindIsWhereTheKiteStopsFalling) {
  // At 1 m/s the rectangle's weight (0.2 kg/m² × 0.96 m² ≈ 1.9 N) exceeds what the wind
  // can hold up: ½ρU²·S·C_L ≈ ½·1.225·1·0.96·1.38 ≈ 0.81 N even at the tables' peak lift
  // coefficient (1.383 at AR 0.68), so it must come down; at 2 m/s (4× that, ≈ 3.2 N) it
  // can fly. So the
  // lowest flyable wind of 1:3:1 is 2 m/s, and 3 m/s, the sweep's top, is only a lower
  // bound of the highest. 20 s flights are enough to land or climb.
  const Json d = designJson("rectangle --wind 1:3:1 --duration 20 -j 2");
  ASSERT_TRUE(d.is_object()) << "tako-design failed";
  ASSERT_EQ(d["runs"].size(), 3u);
  EXPECT_FALSE(d["runs"][0]["flies"].get<bool>());
  EXPECT_NE(d["runs"][0]["reason"].get<std::string>().find("grounded"), std::string::npos) << d["runs"][0].dump();
  EXPECT_DOUBLE_EQ(d["flyable"][0]["min_wind_mps"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(d["flyable"][0]["max_wind_mps"].get<double>(), 3.0);
  EXPECT_TRUE(d["flyable"][0]["max_at_sweep_edge"].get<bool>());
  EXPECT_FALSE(d["flyable"][0]["min_at_sweep_edge"].get<bool>());
}

TEST(DesignTool, BadInputNamesTheOptionOrTheFile) {
  Output o = runDesign("rectangle --wind 15:2:1");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("--wind"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("reversed"), std::string::npos) << o.text;
  o = runDesign("rectangle --wind 2:15:0");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("step"), std::string::npos) << o.text;
  o = runDesign("rectangle --wind 6 --vary bridle_y_m=0.3:0.1:0.1");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("--vary bridle_y_m"), std::string::npos) << o.text;
  o = runDesign("rectangle --wind 6 --vary bridle_y_m=");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("empty"), std::string::npos) << o.text;
  o = runDesign("rectangle --wind 6 --vary wingspan=1:2:1");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("unknown design field \"wingspan\""), std::string::npos) << o.text;
  o = runDesign("rectangle --wind 6 --vary bridle_y_m=0.5:0.9:0.2");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("off the sail"), std::string::npos) << o.text;
  o = runDesign("no-such-kite --wind 6");
  EXPECT_EQ(o.exitCode, 2);
  EXPECT_NE(o.text.find("no-such-kite"), std::string::npos) << o.text;
}
