#pragma once
/// sim/Runner: runs a world headless to the end of its scenario, records each
/// kite's statistics, optionally streams a time series, and builds the JSON summary
/// that `./tako sim` prints (docs/scenario-format.md lists its fields).

#include "tako/core/Json.h"
#include "tako/sim/World.h"

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace tako::sim {

struct RunOptions {
  /// Seconds between rows of the time series (0: no series).
  double traceIntervalS = 0.0;
  /// Where the series goes (CSV with a header row); required when traceIntervalS > 0.
  std::ostream* trace = nullptr;
};

struct RunSummary {
  std::string scenario;
  RunStatus status = RunStatus::Ok;
  std::string message;       ///< why the status is not ok
  double simTimeS = 0.0;
  double wallTimeS = 0.0;
  std::uint64_t steps = 0;
  std::uint64_t stateHash = 0;
  std::vector<KiteSummary> kites;

  double realTimeFactor() const { return wallTimeS > 0.0 ? simTimeS / wallTimeS : 0.0; }
  json::OrderedJson toJson() const;
};

/// Runs `world` until the scenario's duration or until its status is not ok.
RunSummary run(World& world, const RunOptions& options = {});

/// The CSV header of the time series.
std::string traceHeader();
/// Writes one row per kite of the time series for the world's current step.
void writeTraceRows(std::ostream& out, const World& world);

}  // namespace tako::sim
