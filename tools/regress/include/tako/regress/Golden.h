#pragma once
/// regress/Golden: the golden values a scenario's summary is compared with
/// (tests/golden/NAME.json), the tolerances each metric is allowed
/// (tests/golden/tolerances.json, overridable per scenario inside its golden file),
/// and the comparison itself. docs/regress.md describes both file formats.

#include "tako/core/Json.h"
#include "tako/core/Result.h"
#include "tako/regress/Support.h"

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tako::regress {

/// How far a metric may move: |got − golden| ≤ absolute + relative·|golden|.
struct Tolerance {
  double absolute = 0.0;  ///< in the metric's own unit (its name says which)
  double relative = 0.0;  ///< a fraction of the golden value (0.01 is 1 %)
  std::string reason;     ///< why this much (never empty)
  std::string declaredIn; ///< "file: field" where it was declared (for the report)
};

/// The suite-wide tolerances (tests/golden/tolerances.json).
struct ToleranceTable {
  /// By metric field name without indices ("altitude_mean_m").
  std::map<std::string, Tolerance> byField;
  /// For a numeric field that is not listed (e.g. a new summary field).
  Tolerance fallback;
  /// Summary fields that are not compared (wall time, memory, the state hash), with why.
  std::map<std::string, std::string> ignored;
};

/// Reads tests/golden/tolerances.json. Errors name the file and the field
/// (a negative tolerance, a missing reason, an unknown field).
Result<ToleranceTable> loadTolerances(const std::filesystem::path& path);

/// One scenario's golden values.
struct Golden {
  std::string scenario;     ///< the scenario's name (its file's stem)
  std::string source;       ///< the scenario file, relative to the project root
  std::string updated;      ///< when the values were last written (UTC)
  std::string stateHash;    ///< the hash of the run that wrote them (informational: builds differ)
  json::OrderedJson build;  ///< the machine and build that wrote them
  FlatJson metrics;         ///< "kites[0].altitude_mean_m" → value, in summary order
  /// Tolerances for this scenario only, by full metric name or by field name.
  std::map<std::string, Tolerance> overrides;
};

/// Reads one golden file. Errors name the file and the field.
Result<Golden> loadGolden(const std::filesystem::path& path);
/// The golden file's text (overrides first, then metrics), ending with a newline.
std::string formatGolden(const Golden& golden);

/// The metrics of a summary that are compared: every scalar except the ignored fields.
FlatJson summaryMetrics(const json::Json& summary, const ToleranceTable& table);

/// The tolerance that applies to `metric` in `golden` (override by name, override by
/// field, the table's field, the table's fallback).
const Tolerance& toleranceFor(const std::string& metric, const Golden& golden, const ToleranceTable& table);

enum class Verdict { Pass, Fail, Missing, New };
const char* verdictName(Verdict v);

/// One row of the comparison table.
struct MetricRow {
  std::string metric;
  json::Json golden;       ///< null when the metric is new
  json::Json got;          ///< null when it is missing
  double difference = 0.0; ///< got − golden (NaN when either is not a number)
  double allowed = 0.0;    ///< the tolerance's bound at this golden value (0 for exact fields)
  Verdict verdict = Verdict::Pass;
};

/// Compares a run's metrics with a golden. A missing metric fails; a new one does not
/// (it is listed so that --update-golden can take it in).
std::vector<MetricRow> compare(const Golden& golden, const FlatJson& got, const ToleranceTable& table);

/// A value as the table prints it (numbers to 6 significant digits).
std::string formatValue(const json::Json& value);

}  // namespace tako::regress
