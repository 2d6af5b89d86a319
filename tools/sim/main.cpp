// tako-sim: runs one scenario headless and prints its JSON summary on stdout.
//   tako-sim SCENARIO.json [--out trace.csv] [--trace-interval SECONDS]
// A kenka-dako match (a file with time_limit_s, docs/match-format.md) is played to its
// end, and the summary adds its events, winner and results.
// Exit codes: 0 the run finished with status "ok"; 1 it ended "nan" or "diverged";
// 2 bad arguments or a scenario that cannot be read or built.

#include "tako/assets/MatchLoader.h"
#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Log.h"
#include "tako/sim/Match.h"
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

// The process's peak resident set (VmHWM) in MB, or -1 where /proc is missing.
double peakResidentMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::strtod(line.c_str() + 6, nullptr) / 1024.0;
  }
  return -1.0;
}

// The trace goes to a temporary name and is renamed at the end, so an existing trace is
// never half-overwritten by a run that fails.
class TraceFile {
 public:
  // Opens OUT.partial when a trace was asked for; false (after saying why) if it cannot.
  bool open(const std::string& outPath, double traceIntervalS, tako::sim::RunOptions& options) {
    m_outPath = outPath;
    if (outPath.empty()) return true;
    m_stream.open(partialPath(), std::ios::trunc);
    if (!m_stream) {
      std::fprintf(stderr, "tako sim: %s: cannot open the trace file for writing\n", outPath.c_str());
      return false;
    }
    options.trace = &m_stream;
    options.traceIntervalS = traceIntervalS;
    return true;
  }
  // Moves the finished trace into place; false (after saying why) if it cannot.
  bool commit() {
    if (!m_stream.is_open()) return true;
    m_stream.close();
    std::error_code ec;
    std::filesystem::rename(partialPath(), m_outPath, ec);
    if (ec) {
      std::fprintf(stderr, "tako sim: %s: cannot write the trace: %s\n", m_outPath.c_str(), ec.message().c_str());
      return false;
    }
    return true;
  }

 private:
  std::string partialPath() const { return m_outPath + ".partial"; }
  std::string m_outPath;
  std::ofstream m_stream;
};

void printSummary(tako::json::OrderedJson out) {
  out["peak_rss_mb"] = peakResidentMb();
  std::cout << out.dump(2) << '\n';
}

// Plays a match to its end and prints the summary with events and winner.
int runMatchFile(const std::string& path, const std::string& outPath, double traceIntervalS) {
  auto loaded = tako::assets::loadMatchFile(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", loaded.error().describe().c_str());
    return 2;
  }
  auto match = tako::sim::Match::create(loaded->match, loaded->world);
  if (!match.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", match.error().describe().c_str());
    return 2;
  }
  tako::sim::RunOptions options;
  TraceFile trace;
  if (!trace.open(outPath, traceIntervalS, options)) return 2;
  const tako::sim::MatchSummary summary = tako::sim::runMatch(**match, options);
  if (!trace.commit()) return 2;
  printSummary(summary.toJson());
  return summary.run.status == tako::sim::RunStatus::Ok ? 0 : 1;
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

  if (tako::assets::isMatchFile(scenarioPath)) return runMatchFile(scenarioPath, outPath, traceIntervalS);
  auto def = tako::assets::loadWorldDef(scenarioPath);
  if (!def.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", def.error().describe().c_str());
    return 2;
  }
  auto world = tako::sim::World::create(*def);
  if (!world.ok()) {
    std::fprintf(stderr, "tako sim: %s\n", world.error().describe().c_str());
    return 2;
  }

  tako::sim::RunOptions options;
  TraceFile trace;
  if (!trace.open(outPath, traceIntervalS, options)) return 2;
  const tako::sim::RunSummary summary = tako::sim::run(**world, options);
  if (!trace.commit()) return 2;
  printSummary(summary.toJson());
  return summary.status == tako::sim::RunStatus::Ok ? 0 : 1;
}
