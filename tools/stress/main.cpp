// tako-stress: many seeded random flights, each checked for a finite end, strain within
// the 1 % limit and tension within a physical bound (tools/stress/StressCase.h).
//   tako-stress [--runs N] [--seed FIRST] [--duration S] [--reel-probability P]
//               [--out DIR] [--save] [--json FILE] [--quiet]
//   tako-stress --long-run HOURS [--json FILE]
// Run k flies seed FIRST + k. A failing seed is printed with the command that replays
// it, and its scenario is written to DIR/stress-SEED.json (default out/stress/) for `./tako sim` (--save
// writes every case's).
// Exit codes: 0 every run passed; 1 a run failed; 2 bad arguments or no content.

#include "LongRun.h"
#include "StressCase.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

int usage(const char* message) {
  if (message != nullptr) std::fprintf(stderr, "tako stress: %s\n", message);
  std::fprintf(stderr,
               "usage: tako stress [--runs N] [--seed FIRST] [--duration S] [--reel-probability P] [--out DIR] "
               "[--save] [--json FILE] [--quiet]\n       tako stress --long-run HOURS [--json FILE]\n");
  return 2;
}

bool parseNumber(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

// The long run's report and its pass/fail: the line's rest length unchanged, the
// energy without a trend worth 10 % of its mean over the run, resident memory growing
// by less than 4 MB after the first window, strain within the 1 % limit.
int longRun(double hours, const std::filesystem::path& jsonPath) {
  tako::stress::LongRunOptions o;
  o.durationS = hours * 3600.0;
  auto r = tako::stress::runLongFlight(o);
  if (!r.ok()) {
    std::fprintf(stderr, "tako stress: %s\n", r.error().describe().c_str());
    return 2;
  }
  std::printf("long run: %.3f h simulated (%llu steps) in %.0f s wall, status %s\n", r->simTimeS / 3600.0,
              static_cast<unsigned long long>(r->steps), r->wallTimeS, r->status.c_str());
  std::printf("%10s %10s %12s %12s %12s %12s %10s\n", "from_s", "to_s", "energy_J", "energy_max_J", "rest_len_m",
              "stretched_m", "rss_MB");
  tako::json::OrderedJson windows = tako::json::OrderedJson::array();
  for (const auto& w : r->windows) {
    std::printf("%10.0f %10.0f %12.3f %12.3f %12.6f %12.4f %10.1f\n", w.startS, w.endS, w.energyMeanJ, w.energyMaxJ,
                w.restLengthM, w.chordLengthMeanM, w.residentMb);
    windows.push_back({{"from_s", w.startS},
                       {"to_s", w.endS},
                       {"energy_mean_j", w.energyMeanJ},
                       {"energy_max_j", w.energyMaxJ},
                       {"rest_length_m", w.restLengthM},
                       {"stretched_length_mean_m", w.chordLengthMeanM},
                       {"tension_mean_n", w.tensionMeanN},
                       {"resident_mb", w.residentMb}});
  }
  auto drop = tako::stress::runWindlessDrop(50.0, 60.0, 0.001);
  if (!drop.ok()) {
    std::fprintf(stderr, "tako stress: %s\n", drop.error().describe().c_str());
    return 2;
  }
  const double trend = std::abs(r->energySlopeJPerH) * hours;
  std::printf(
      "rest length drift %.3g m; energy trend %.4f J/h (%.2f %% of the mean %.3f J over the run); "
      "resident growth %.2f MB; max strain %.5f\n",
      r->restLengthDriftM, r->energySlopeJPerH, 100.0 * trend / r->energyMeanJ, r->energyMeanJ, r->residentGrowthMb,
      r->maxStrain);
  std::printf(
      "windless drop (50 m line, 60 s): energy at release %.3f J, largest after %.3f J, final %.3f J, status %s\n",
      drop->initialEnergyJ, drop->maxEnergyJ, drop->finalEnergyJ, drop->status.c_str());
  const bool pass = r->status == "ok" && r->simTimeS >= o.durationS - 1e-6 && r->restLengthDriftM < 1e-9 &&
                    trend < 0.1 * r->energyMeanJ && r->residentGrowthMb < 4.0 &&
                    r->maxStrain <= tako::stress::kStrainLimit && drop->status == "ok" &&
                    drop->maxEnergyJ <= drop->initialEnergyJ;
  if (!jsonPath.empty()) {
    tako::json::OrderedJson out = {
        {"simulated_h", r->simTimeS / 3600.0},
        {"wall_s", r->wallTimeS},
        {"status", r->status},
        {"rest_length_drift_m", r->restLengthDriftM},
        {"energy_slope_j_per_h", r->energySlopeJPerH},
        {"energy_mean_j", r->energyMeanJ},
        {"resident_growth_mb", r->residentGrowthMb},
        {"max_strain", r->maxStrain},
        {"windows", windows},
        {"drop", {{"initial_j", drop->initialEnergyJ}, {"max_j", drop->maxEnergyJ}, {"final_j", drop->finalEnergyJ}}},
        {"passed", pass}};
    std::ofstream(jsonPath) << out.dump(2) << "\n";
  }
  std::printf("long run: %s\n", pass ? "pass" : "FAIL");
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  double runs = 100, firstSeed = 1;
  tako::stress::CaseOptions options;
  std::filesystem::path outDir = std::filesystem::path(TAKO_SOURCE_DIR) / "out" / "stress", jsonPath;
  bool quiet = false, saveAll = false;
  double longRunHours = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool hasValue = i + 1 < argc;
    if (arg == "--runs" && hasValue) {
      if (!parseNumber(argv[++i], runs) || runs < 1 || runs != std::floor(runs))
        return usage("--runs expects a whole number >= 1");
    } else if (arg == "--seed" && hasValue) {
      if (!parseNumber(argv[++i], firstSeed) || firstSeed < 0 || firstSeed != std::floor(firstSeed) || firstSeed > 9e15)
        return usage("--seed expects a whole number >= 0");
    } else if (arg == "--duration" && hasValue) {
      if (!parseNumber(argv[++i], options.holdDurationS) ||
          !(options.holdDurationS >= 3.0 && options.holdDurationS <= 3600.0))
        return usage("--duration expects seconds in [3, 3600]");
    } else if (arg == "--reel-probability" && hasValue) {
      if (!parseNumber(argv[++i], options.reelProbability) ||
          !(options.reelProbability >= 0.0 && options.reelProbability <= 1.0))
        return usage("--reel-probability expects a number in [0, 1]");
    } else if (arg == "--out" && hasValue) {
      outDir = argv[++i];
    } else if (arg == "--json" && hasValue) {
      jsonPath = argv[++i];
    } else if (arg == "--long-run" && hasValue) {
      if (!parseNumber(argv[++i], longRunHours) || !(longRunHours > 0.0 && longRunHours <= 24.0))
        return usage("--long-run expects hours in (0, 24]");
    } else if (arg == "--save") {
      saveAll = true;
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "-h" || arg == "--help") {
      usage(nullptr);
      return 0;
    } else {
      return usage(("unknown or incomplete option " + arg).c_str());
    }
  }
  if (longRunHours > 0.0) return longRun(longRunHours, jsonPath);
  auto catalog = tako::stress::listCatalog();
  if (!catalog.ok()) {
    std::fprintf(stderr, "tako stress: %s\n", catalog.error().describe().c_str());
    return 2;
  }

  const auto start = std::chrono::steady_clock::now();
  const auto count = static_cast<std::uint64_t>(runs);
  const auto seed0 = static_cast<std::uint64_t>(firstSeed);
  std::uint64_t failed = 0;
  double simS = 0.0, worstStrain = 0.0, worstTensionRatio = 0.0, worstAirspeedRatio = 0.0, worstTensionN = 0.0,
         worstSteadyRatio = 0.0;
  // The seed of each worst figure, so the run closest to a bound can be replayed and studied.
  std::uint64_t worstStrainSeed = seed0, worstTensionSeed = seed0, worstAirspeedSeed = seed0;
  tako::json::OrderedJson failures = tako::json::OrderedJson::array();
  for (std::uint64_t k = 0; k < count; ++k) {
    const tako::stress::StressCase c = tako::stress::makeCase(seed0 + k, *catalog, options);
    const tako::stress::CaseResult r = tako::stress::runCase(c);
    simS += r.simTimeS;
    if (r.maxStrain > worstStrain) {
      worstStrain = r.maxStrain;
      worstStrainSeed = c.seed;
    }
    worstTensionN = std::max(worstTensionN, r.maxTensionN);
    if (r.tensionBoundN > 0 && r.maxTensionN / r.tensionBoundN > worstTensionRatio) {
      worstTensionRatio = r.maxTensionN / r.tensionBoundN;
      worstTensionSeed = c.seed;
    }
    if (r.steadyBoundN > 0) worstSteadyRatio = std::max(worstSteadyRatio, r.maxTensionN / r.steadyBoundN);
    if (r.airspeedBoundMps > 0 && r.maxAirspeedMps / r.airspeedBoundMps > worstAirspeedRatio) {
      worstAirspeedRatio = r.maxAirspeedMps / r.airspeedBoundMps;
      worstAirspeedSeed = c.seed;
    }
    const auto file = outDir / ("stress-" + std::to_string(c.seed) + ".json");
    if (saveAll || !r.passed()) {
      std::error_code ec;
      std::filesystem::create_directories(outDir, ec);
      std::ofstream(file) << tako::stress::toScenarioJson(c).dump(2) << "\n";
    }
    if (r.passed()) {
      if (!quiet)
        std::printf(
            "pass  %s | strain %.5f, tension %.1f N (bound %.0f, steady part %.0f), airspeed %.1f m/s (bound %.0f), "
            "line %.1f-%.1f m, %.1f s wall\n",
            tako::stress::describe(c).c_str(), r.maxStrain, r.maxTensionN, r.tensionBoundN, r.steadyBoundN,
            r.maxAirspeedMps, r.airspeedBoundMps, r.minLineOutM, r.maxLineOutM, r.wallTimeS);
      std::fflush(stdout);
      continue;
    }
    ++failed;
    std::printf("FAIL  %s\n", tako::stress::describe(c).c_str());
    for (const std::string& f : r.failures) std::printf("      %s\n", f.c_str());
    // The options that shape a case belong to its replay.
    std::string replay = tako::stress::replayCommand(c);
    const tako::stress::CaseOptions defaults;
    if (options.holdDurationS != defaults.holdDurationS)
      replay += " --duration " + std::to_string(options.holdDurationS);
    if (options.reelProbability != defaults.reelProbability)
      replay += " --reel-probability " + std::to_string(options.reelProbability);
    std::printf("      replay: %s   (or ./tako sim %s)\n", replay.c_str(), file.string().c_str());
    std::fflush(stdout);
    failures.push_back(
        {{"seed", c.seed}, {"case", tako::stress::describe(c)}, {"failures", r.failures}, {"scenario", file.string()}});
  }
  const double wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "stress: %llu run(s), %llu failed; %.3f h simulated in %.0f s wall; worst strain %.5f (seed %llu), worst tension "
      "%.1f N, worst tension/bound %.3f (seed %llu; /steady part %.3f), worst airspeed/bound %.3f (seed %llu)\n",
      static_cast<unsigned long long>(count), static_cast<unsigned long long>(failed), simS / 3600.0, wallS,
      worstStrain, static_cast<unsigned long long>(worstStrainSeed), worstTensionN, worstTensionRatio,
      static_cast<unsigned long long>(worstTensionSeed), worstSteadyRatio, worstAirspeedRatio,
      static_cast<unsigned long long>(worstAirspeedSeed));
  if (!jsonPath.empty()) {
    tako::json::OrderedJson summary = {{"runs", count},
                                       {"first_seed", seed0},
                                       {"failed", failed},
                                       {"simulated_h", simS / 3600.0},
                                       {"wall_s", wallS},
                                       {"worst_strain", worstStrain},
                                       {"worst_strain_seed", worstStrainSeed},
                                       {"worst_tension_n", worstTensionN},
                                       {"worst_tension_over_bound", worstTensionRatio},
                                       {"worst_tension_seed", worstTensionSeed},
                                       {"worst_tension_over_steady_part", worstSteadyRatio},
                                       {"worst_airspeed_over_bound", worstAirspeedRatio},
                                       {"worst_airspeed_seed", worstAirspeedSeed},
                                       {"failures", failures}};
    std::ofstream(jsonPath) << summary.dump(2) << "\n";
  }
  return failed == 0 ? 0 : 1;
}
