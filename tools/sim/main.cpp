// tako-sim: runs one scenario headless and prints its JSON summary on stdout.
//   tako-sim SCENARIO.json [--out trace.csv] [--trace-interval SECONDS]
// Exit codes: 0 the run finished with status "ok"; 1 it ended "nan" or "diverged";
// 2 bad arguments or a scenario that cannot be read or built.

#include "tako/core/Log.h"
#include "tako/sim/Runner.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/World.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace {

int usage(const char* message) {
  if (message != nullptr) std::fprintf(stderr, "tako sim: %s\n", message);
  std::fprintf(stderr, "usage: tako sim SCENARIO.json [--out trace.csv] [--trace-interval SECONDS]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenarioPath, outPath;
  double traceIntervalS = 0.01;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--out" && i + 1 < argc) {
      outPath = argv[++i];
    } else if (arg == "--trace-interval" && i + 1 < argc) {
      char* end = nullptr;
      traceIntervalS = std::strtod(argv[++i], &end);
      if (end == nullptr || *end != '\0' || !(traceIntervalS > 0.0)) return usage("--trace-interval expects a number of seconds > 0");
    } else if (arg == "-h" || arg == "--help") {
      usage(nullptr);
      return 0;
    } else if (!arg.empty() && arg[0] == '-') {
      return usage(("unknown option " + arg).c_str());
    } else if (scenarioPath.empty()) {
      scenarioPath = arg;
    } else {
      return usage("expected one scenario file");
    }
  }
  if (scenarioPath.empty()) return usage("expected a scenario file");

  auto scenario = tako::sim::loadScenarioFile(scenarioPath);
  if (!scenario.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", scenario.error().describe().c_str());
    return 2;
  }
  auto world = tako::sim::World::create(*scenario);
  if (!world.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", world.error().describe().c_str());
    return 2;
  }

  tako::sim::RunOptions options;
  std::ofstream trace;
  std::string tracePartial;
  if (!outPath.empty()) {
    // Write to a temporary name and rename at the end, so an existing trace is never
    // half-overwritten by a run that fails.
    tracePartial = outPath + ".partial";
    trace.open(tracePartial, std::ios::trunc);
    if (!trace) {
      std::fprintf(stderr, "tako sim: %s: cannot open the trace file for writing\n", outPath.c_str());
      return 2;
    }
    options.trace = &trace;
    options.traceIntervalS = traceIntervalS;
  }

  const tako::sim::RunSummary summary = tako::sim::run(**world, options);
  if (trace.is_open()) {
    trace.close();
    std::error_code ec;
    std::filesystem::rename(tracePartial, outPath, ec);
    if (ec) {
      std::fprintf(stderr, "tako sim: %s: cannot write the trace: %s\n", outPath.c_str(), ec.message().c_str());
      return 2;
    }
  }
  std::cout << summary.toJson().dump(2) << '\n';
  return summary.status == tako::sim::RunStatus::Ok ? 0 : 1;
}
