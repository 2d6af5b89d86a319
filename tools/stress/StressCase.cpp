#include "StressCase.h"

#include "tako/aero/KiteAero.h"
#include "tako/assets/EnvironmentLoader.h"
#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Math.h"
#include "tako/core/Paths.h"
#include "tako/core/Rng.h"
#include "tako/fluid/Gusts.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/World.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace tako::stress {
namespace {

// The reel's capacity beyond the launch length: sim::World gives every string
// maxLengthM = line_length_m + 30 m.
constexpr double kReelCapacityM = 30.0;
// The hand's speed limit in physics (PhysicsWorldDef::maxHandSpeedMps) and the
// largest yank the issue asks for.
constexpr double kMaxYankMps = 20.0;
// The tension filter's time constant (PhysicsWorldDef::tensionFilterTimeS): the
// readings checked here pass through it.
constexpr double kTensionFilterS = 0.01;

// Segments per string as sim::World chooses them (about 0.5 m, 10 to 120).
double segmentLengthM(double lineM) {
  return lineM / std::clamp(static_cast<double>(std::lround(lineM / 0.5)), 10.0, 120.0);
}

// A value drawn uniformly, but with a tenth of the draws at each end of the range:
// the limits are where things break, and a uniform draw almost never hits them.
double withEnds(Rng& rng, double lo, double hi) {
  const double u = rng.uniform01();
  if (u < 0.1) return lo;
  if (u < 0.2) return hi;
  return rng.uniform(lo, hi);
}

// A number with `decimals` digits after the point.
std::string fmt(int decimals, double a) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, a);
  return buffer;
}

bool finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace

Result<Catalog> listCatalog() {
  Catalog c;
  std::error_code ec;
  const auto kites = paths::contentPath("kites");
  for (const auto& entry : std::filesystem::directory_iterator(kites, ec)) {
    const auto& p = entry.path();
    if (entry.is_regular_file() && p.extension() == ".json") c.kites.push_back(p.stem().string());
    if (entry.is_directory() && std::filesystem::is_regular_file(p / "kite.json"))
      c.kites.push_back(p.filename().string());
  }
  if (ec) return makeError(kites.string(), "", "cannot list the kites: " + ec.message());
  const auto envs = paths::contentPath("environments");
  for (const auto& entry : std::filesystem::directory_iterator(envs, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json")
      c.environments.push_back(entry.path().stem().string());
  }
  if (ec) return makeError(envs.string(), "", "cannot list the environments: " + ec.message());
  // Sorted, so that a seed names the same kite and environment on every machine.
  std::sort(c.kites.begin(), c.kites.end());
  std::sort(c.environments.begin(), c.environments.end());
  if (c.kites.empty() || c.environments.empty())
    return makeError(paths::contentDir().string(), "", "expected at least one kite and one environment");
  for (const std::string& name : c.environments) {
    auto env = assets::loadEnvironment(name);
    if (!env.ok()) return env.error();
    c.grounds.push_back(LaunchGround{env->terrain, env->def.flyerXM, env->def.flyerZM});
  }
  return c;
}

StressCase makeCase(std::uint64_t seed, const Catalog& catalog, const CaseOptions& options) {
  StressCase c;
  c.seed = seed;
  // Every kite × environment pair within K·E consecutive seeds; the rest is random.
  const std::uint64_t kites = catalog.kites.size();
  c.kite = catalog.kites[seed % kites];
  c.environment = catalog.environments[(seed / kites) % catalog.environments.size()];
  // Its own stream, so the case's draws and the run's gusts (seeded by `seed`) differ.
  Rng rng = Rng(seed).fork(0x5757e55);

  c.windSpeedMps = withEnds(rng, 0.0, 25.0);
  c.windDirectionDeg = rng.uniform(-180.0, 180.0);
  c.gustAmplitude = withEnds(rng, 0.0, 0.4);
  c.gustTimeScaleS = rng.uniform(0.5, 8.0);
  // Log-uniform: short and long lines equally often, with both ends hit.
  c.lineLengthM = std::exp(withEnds(rng, std::log(5.0), std::log(300.0)));
  c.dtS = withEnds(rng, 0.0005, 0.004);
  // The wind grid steps every ≈ 10 ms whatever dt is, as in the shipped scenarios.
  c.windSubsteps = std::max(1, static_cast<int>(std::lround(0.01 / c.dtS)));
  c.launchElevationDeg = rng.uniform(20.0, 60.0);
  c.launchAzimuthDeg = rng.uniform(-30.0, 30.0);
  // The launch as sim::World places it: the bridle a line's length from the hand (1.5 m
  // above the flyer's spot), downwind turned by the azimuth, raised by the elevation.
  // Raising it draws nothing, so every other draw of the seed stays what it was.
  const LaunchGround& ground = catalog.grounds[(seed / kites) % catalog.environments.size()];
  const Vec3 hand(ground.flyerXM, ground.terrain.heightAt(ground.flyerXM, ground.flyerZM) + 1.5, ground.flyerZM);
  const Vec3 downwind =
      Eigen::AngleAxisd(degToRad(-c.launchAzimuthDeg), worldUp()) * fluid::windDirection(c.windDirectionDeg);
  const auto clearanceM = [&] {
    const double e = degToRad(c.launchElevationDeg);
    const Vec3 bridle = hand + c.lineLengthM * (std::cos(e) * downwind + std::sin(e) * worldUp());
    return bridle.y() - ground.terrain.heightAt(bridle.x(), bridle.z());
  };
  while (clearanceM() < kLaunchClearanceM && c.launchElevationDeg + 5.0 <= 85.0) c.launchElevationDeg += 5.0;

  // Reel out past the reel's capacity, hold, then in past the shortest line. The rate
  // is high enough that reeling the whole line in takes at most 30 s.
  c.durationS = options.holdDurationS;
  if (rng.uniform01() < options.reelProbability) {
    const double lo = std::max(2.0, (c.lineLengthM + kReelCapacityM) / 30.0);
    c.reelRateMps = rng.uniform(std::min(lo, 10.0), 10.0);
    c.reelOutStartS = rng.uniform(2.0, 4.0);
    c.reelOutDurationS = kReelCapacityM / c.reelRateMps + 1.0;
    c.reelInStartS = c.reelOutStartS + c.reelOutDurationS + 1.0;
    c.reelInDurationS = (c.lineLengthM + kReelCapacityM) / c.reelRateMps + 1.0;
    c.durationS = std::max(c.durationS, c.reelInStartS + c.reelInDurationS + 2.0);
  }

  // Up to three yanks anywhere after the launch, up to 20 m/s in any direction that
  // keeps the hand above the ground (it starts 1.5 m up). Yanks may overlap and come in
  // any order, so the hand's lowest point is taken as if every downward one added up.
  const auto yanks = rng.below(4);
  double handLowestY = 1.5;
  for (std::uint64_t i = 0; i < yanks; ++i) {
    Yank y;
    y.startS = rng.uniform(2.0, c.durationS - 1.0);
    y.durationS = rng.uniform(0.05, 0.5);
    const double speed = withEnds(rng, 2.0, kMaxYankMps);
    Vec3 dir(rng.normal(), rng.normal(), rng.normal());
    if (dir.norm() < 1e-6) dir = Vec3::UnitY();
    dir.normalize();
    if (handLowestY + dir.y() * speed * y.durationS < 0.3) dir.y() = -dir.y();
    handLowestY += std::min(0.0, dir.y() * speed * y.durationS);
    for (int k = 0; k < 3; ++k) y.velocity[k] = speed * dir[k];
    c.yanks.push_back(y);
  }
  std::sort(c.yanks.begin(), c.yanks.end(), [](const Yank& a, const Yank& b) { return a.startS < b.startS; });
  return c;
}

json::OrderedJson toScenarioJson(const StressCase& c) {
  using J = json::OrderedJson;
  J controls = J::array();
  if (c.reelRateMps > 0.0) {
    controls.push_back({{"type", "reel"},
                        {"rate_mps", c.reelRateMps},
                        {"start_s", c.reelOutStartS},
                        {"duration_s", c.reelOutDurationS}});
    controls.push_back({{"type", "reel"},
                        {"rate_mps", -c.reelRateMps},
                        {"start_s", c.reelInStartS},
                        {"duration_s", c.reelInDurationS}});
  }
  for (const Yank& y : c.yanks)
    controls.push_back({{"type", "pull"},
                        {"velocity_mps", J::array({y.velocity[0], y.velocity[1], y.velocity[2]})},
                        {"start_s", y.startS},
                        {"duration_s", y.durationS}});
  J kite = {{"kite", c.kite},
            {"line_length_m", c.lineLengthM},
            {"hand", J::array({0.0, 1.5, 0.0})},
            {"launch", {{"elevation_deg", c.launchElevationDeg}, {"azimuth_deg", c.launchAzimuthDeg}}}};
  if (!controls.empty()) kite["control"] = controls;
  return J{{"name", "stress-" + std::to_string(c.seed)},
           {"description", describe(c)},
           {"duration_s", c.durationS},
           {"dt_s", c.dtS},
           {"wind_substeps", c.windSubsteps},
           {"seed", c.seed},
           {"environment", c.environment},
           {"wind",
            {{"speed_mps", c.windSpeedMps},
             {"direction_deg", c.windDirectionDeg},
             {"gust_amplitude", c.gustAmplitude},
             {"gust_time_scale_s", c.gustTimeScaleS}}},
           {"kites", J::array({kite})}};
}

Result<StressCase> caseFromScenarioJson(const json::Json& j, const std::string& file) {
  // The inverse of toScenarioJson, field for field; nlohmann's lookups throw on a missing
  // field or a wrong type, and that becomes the error.
  try {
    StressCase c;
    c.seed = j.at("seed").get<std::uint64_t>();
    c.durationS = j.at("duration_s").get<double>();
    c.dtS = j.at("dt_s").get<double>();
    c.windSubsteps = j.at("wind_substeps").get<int>();
    c.environment = j.at("environment").get<std::string>();
    const json::Json& wind = j.at("wind");
    c.windSpeedMps = wind.at("speed_mps").get<double>();
    c.windDirectionDeg = wind.at("direction_deg").get<double>();
    c.gustAmplitude = wind.at("gust_amplitude").get<double>();
    c.gustTimeScaleS = wind.at("gust_time_scale_s").get<double>();
    const json::Json& kites = j.at("kites");
    if (kites.size() != 1) return makeError(file, "kites", "a stress case flies one kite");
    const json::Json& kite = kites.at(0);
    c.kite = kite.at("kite").get<std::string>();
    c.lineLengthM = kite.at("line_length_m").get<double>();
    c.launchElevationDeg = kite.at("launch").at("elevation_deg").get<double>();
    c.launchAzimuthDeg = kite.at("launch").at("azimuth_deg").get<double>();
    int reels = 0;
    for (const json::Json& control : kite.value("control", json::Json::array())) {
      const std::string type = control.at("type").get<std::string>();
      const double startS = control.at("start_s").get<double>(), durationS = control.at("duration_s").get<double>();
      if (type == "reel") {
        const double rate = control.at("rate_mps").get<double>();
        if (rate > 0.0 && reels == 0) {
          c.reelRateMps = rate;
          c.reelOutStartS = startS;
          c.reelOutDurationS = durationS;
        } else if (rate < 0.0 && reels == 1 && rate == -c.reelRateMps) {
          c.reelInStartS = startS;
          c.reelInDurationS = durationS;
        } else {
          return makeError(file, "kites[0].control", "expected one reel out and then one reel in at the same rate");
        }
        ++reels;
      } else if (type == "pull") {
        Yank y;
        y.startS = startS;
        y.durationS = durationS;
        for (std::size_t i = 0; i < 3; ++i) y.velocity[i] = control.at("velocity_mps").at(i).get<double>();
        c.yanks.push_back(y);
      } else {
        return makeError(file, "kites[0].control", "unexpected control type '" + type + "'");
      }
    }
    if (reels == 1) return makeError(file, "kites[0].control", "a reel out without its reel in");
    return c;
  } catch (const std::exception& e) {
    return makeError(file, "", std::string("not a stress case: ") + e.what());
  }
}

std::string describe(const StressCase& c) {
  std::string s = "seed " + std::to_string(c.seed) + ": " + c.kite + " over " + c.environment + ", wind " +
                  fmt(1, c.windSpeedMps) + " m/s toward " + fmt(0, c.windDirectionDeg) + " deg, gusts " +
                  fmt(2, c.gustAmplitude) + " over " + fmt(1, c.gustTimeScaleS) + " s, line " + fmt(1, c.lineLengthM) +
                  " m, dt " + fmt(2, c.dtS * 1000.0) + " ms, " + std::to_string(c.yanks.size()) + " yank(s)";
  double fastest = 0.0;
  for (const Yank& y : c.yanks) fastest = std::max(fastest, std::hypot(y.velocity[0], y.velocity[1], y.velocity[2]));
  if (!c.yanks.empty()) s += " up to " + fmt(1, fastest) + " m/s";
  if (c.reelRateMps > 0.0) s += ", reel out and in at " + fmt(1, c.reelRateMps) + " m/s";
  return s + ", " + fmt(1, c.durationS) + " s";
}

std::string replayCommand(const StressCase& c) {
  return "./tako stress --seed " + std::to_string(c.seed) + " --runs 1";
}

CaseResult runCase(const StressCase& c) {
  const auto wallStart = std::chrono::steady_clock::now();
  CaseResult r;
  const std::string file = "<stress seed " + std::to_string(c.seed) + ">";
  // Through the same path as `./tako sim`: the scenario file's parser, then assets.
  auto scenario = sim::parseScenario(json::Json::parse(toScenarioJson(c).dump()), file);
  if (!scenario.ok()) {
    r.status = scenario.error().describe();
    r.failures.push_back("the case's scenario does not parse: " + r.status);
    return r;
  }
  auto def = assets::resolveScenario(*scenario);
  if (!def.ok()) {
    r.status = def.error().describe();
    r.failures.push_back("the case's scenario does not resolve: " + r.status);
    return r;
  }
  auto created = sim::World::create(*def);
  if (!created.ok()) {
    r.status = created.error().describe();
    r.failures.push_back("the world cannot be built: " + r.status);
    return r;
  }
  r.built = true;
  sim::World& world = **created;

  // The kite's aerodynamics, for the bounds below.
  auto kiteAero = aero::KiteAero::create(def->kites[0], def->tables, def->coefficientModel);
  if (!kiteAero.ok()) {
    r.failures.push_back("the kite's aerodynamics cannot be built: " + kiteAero.error().describe());
    return r;
  }
  // Over every α: the largest resultant coefficient and lift/drag ratio, and the
  // smallest drag. The tables give CD = 0 edge-on; a real plate keeps its skin friction,
  // Cf ≈ 0.005 a side at these Reynolds numbers, so CD is taken as at least 0.01.
  double crMax = 0.0, liftOverDragMax = 0.0, cdMin = 1e9;
  for (int i = 0; i <= 360; ++i) {
    const aero::Coefficients co = kiteAero->coefficientsAt(0.25 * static_cast<double>(i) * kPi / 180.0);
    crMax = std::max(crMax, std::hypot(co.cl, co.cd));
    cdMin = std::min(cdMin, std::max(co.cd, 0.01));
    liftOverDragMax = std::max(liftOverDragMax, std::abs(co.cl) / std::max(co.cd, 0.01));
  }

  const auto totalSteps = static_cast<std::uint64_t>(std::llround(c.durationS / c.dtS));
  sim::KiteSample prev = world.kiteSample(0);
  r.minLineOutM = r.maxLineOutM = prev.lineOutM;
  double maxKiteSpeed = 0.0, maxHandSpeed = 0.0, maxKiteHeightM = prev.kitePositionM.y();
  auto fail = [&](const std::string& what) {
    if (r.failures.size() < 8) r.failures.push_back(what + " at t = " + fmt(3, world.timeS()) + " s");
  };
  while (world.steps() < totalSteps) {
    if (world.step() != sim::RunStatus::Ok) {
      fail(std::string("the run ended ") + sim::runStatusName(world.status()) + ": " + world.statusMessage());
      break;
    }
    const sim::KiteSample& s = world.kiteSample(0);
    if (!finite(s.kitePositionM) || !finite(s.handPositionM) || !finite(s.windAtKiteMps) ||
        !std::isfinite(s.tensionAtHandN) || !std::isfinite(s.tensionAtKiteN) || !std::isfinite(s.maxStrain) ||
        !std::isfinite(s.lineOutM)) {
      fail("a sample is not finite");
      break;
    }
    r.maxStrain = std::max(r.maxStrain, s.maxStrain);
    r.maxTensionN = std::max({r.maxTensionN, s.tensionAtHandN, s.tensionAtKiteN});
    r.maxWindMps = std::max(r.maxWindMps, s.windAtKiteMps.norm());
    r.minLineOutM = std::min(r.minLineOutM, s.lineOutM);
    r.maxLineOutM = std::max(r.maxLineOutM, s.lineOutM);
    const Vec3 kiteVelocity = (s.kitePositionM - prev.kitePositionM) / c.dtS;
    maxKiteSpeed = std::max(maxKiteSpeed, kiteVelocity.norm());
    maxHandSpeed = std::max(maxHandSpeed, (s.handPositionM - prev.handPositionM).norm() / c.dtS);
    r.maxAirspeedMps = std::max(r.maxAirspeedMps, (s.windAtKiteMps - kiteVelocity).norm());
    maxKiteHeightM = std::max(maxKiteHeightM, s.kitePositionM.y());
    prev = s;
  }
  r.simTimeS = world.timeS();
  r.steps = world.steps();
  r.status = sim::runStatusName(world.status());
  // Finite to the end: every node of the string and tails, not only the sampled ends.
  sim::WorldSnapshot snap;
  world.snapshot(snap);
  for (const sim::KiteView& k : snap.kites) {
    bool nodesFinite = std::all_of(k.string.nodesWorldM.begin(), k.string.nodesWorldM.end(), finite);
    for (const sim::RopeView& t : k.tails)
      nodesFinite = nodesFinite && std::all_of(t.nodesWorldM.begin(), t.nodesWorldM.end(), finite);
    if (!nodesFinite || !finite(k.positionWorldM) || !finite(k.velocityWorldMps)) fail("the final state is not finite");
  }

  // The hand never outruns the physics' speed limit (the yank's 20 m/s), to 0.1 %.
  if (maxHandSpeed > kMaxYankMps * 1.001) fail("hand speed " + fmt(3, maxHandSpeed) + " m/s above 20 m/s");

  // Strain: the paper's 1 % extension limit (§3.5), which the projection enforces.
  if (r.maxStrain > kStrainLimit) fail("strain " + fmt(6, r.maxStrain) + " above the 1 % limit");

  // Line length: never more than the reel holds nor less than nothing; a reel phase
  // reaches both limits (within a segment's play: the reel splits and merges segments
  // between 0.5 and 1.5 rest lengths, and stops at two segments).
  const double segM = segmentLengthM(c.lineLengthM);
  if (r.maxLineOutM > c.lineLengthM + kReelCapacityM + 1e-6)
    fail("line out " + fmt(3, r.maxLineOutM) + " m beyond the reel");
  if (!(r.minLineOutM > 0.0)) fail("line out " + fmt(3, r.minLineOutM) + " m is not positive");
  if (c.reelRateMps > 0.0 && r.simTimeS >= c.reelInStartS + c.reelInDurationS) {
    if (r.maxLineOutM < c.lineLengthM + kReelCapacityM - 1e-6)
      fail("the reel never reached its capacity (" + fmt(3, r.maxLineOutM) + " m)");
    if (r.minLineOutM > 2.5 * segM) fail("the reel never reached the shortest line (" + fmt(3, r.minLineOutM) + " m)");
  }

  // Airspeed: a kite crossing the wind flies at most at its lift/drag ratio times the
  // wind (Loyd's crosswind limit), so its airspeed stays below (1 + (L/D)max)·U; a moving
  // hand can add up to twice its own speed (a taut line snapping the kite after it,
  // as in an elastic collision); the reel adds its rate; and with no wind the kite can
  // gain no more than its fall: an edge-on dive at its terminal speed √(2mg / (ρ S CD,min))
  // or, swinging down its line like a pendulum, √(2g·h) from its greatest height above
  // the lowest ground. The wind is the strongest met at the kite, +10 % for the elements
  // a half span away.
  const double mKite = kiteAero->massProperties().massKg;
  double mTails = 0.0;
  for (const aero::TailDef& t : def->kites[0].tails) mTails += t.massKg;
  const double rho = def->airDensityKgM3, g = def->gravityMps2;
  const double area = kiteAero->sailAreaM2();
  const double windMax = 1.1 * r.maxWindMps;
  const double dive = std::sqrt(2.0 * (mKite + mTails) * g / (rho * area * cdMin));
  const double swing = std::sqrt(2.0 * g * std::max(0.0, maxKiteHeightM - def->terrain.minHeightM()));
  r.airspeedBoundMps = (1.0 + liftOverDragMax) * windMax + 2.0 * maxHandSpeed + c.reelRateMps + std::max(dive, swing);
  if (r.maxAirspeedMps > r.airspeedBoundMps)
    fail("airspeed " + fmt(2, r.maxAirspeedMps) + " m/s above the bound " + fmt(2, r.airspeedBoundMps) + " m/s");

  // Tension: the largest aerodynamic force at the airspeeds met, ½ρu²·S·CR,max (CR the
  // largest resultant coefficient of this kite's model, both ways of α), plus the whole
  // line broadside at the wind plus the hand's speed (½ρu²·d·L·Cd), plus the weight of
  // kite, tails and line; doubled (a load applied suddenly to an elastic line peaks at
  // twice its static value). Plus the snatch of a taut line stopping kite, tails and line
  // dead against a hand moving the other way: an impulse m·Δv, which the one-pole
  // tension filter (τ = 10 ms) reads as at most m·Δv/τ.
  const auto& line = def->kites[0].line;
  const double lineM = r.maxLineOutM;
  const double mLine = line.massPerMKg * lineM;
  const double u = 1.1 * r.maxAirspeedMps;
  const double uLine = windMax + maxHandSpeed;
  const double aeroN = 0.5 * rho * u * u * area * crMax;
  const double lineDragN = 0.5 * rho * uLine * uLine * line.diameterM * lineM * line.dragCoefficient;
  const double weightN = (mKite + mTails + mLine) * g;
  const double snatchN = (mKite + mTails + mLine) * (maxKiteSpeed + maxHandSpeed) / std::max(kTensionFilterS, c.dtS);
  r.steadyBoundN = 2.0 * (aeroN + lineDragN + weightN);
  r.tensionBoundN = r.steadyBoundN + snatchN;
  if (r.maxTensionN > r.tensionBoundN)
    fail("tension " + fmt(1, r.maxTensionN) + " N above the bound " + fmt(1, r.tensionBoundN) + " N");
  r.wallTimeS = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  return r;
}

}  // namespace tako::stress
