#pragma once
/// regress/Support: the plumbing shared by `tako-regress` and `tako-design`: running
/// child processes in parallel on the local cores, reading a run's time series
/// (the CSV that sim::run writes), flattening a JSON summary into named metrics,
/// a progress display, range parsing and PNG line plots. It knows nothing of goldens
/// (regress/Golden.h) or of kite design (tools/design).

#include "tako/core/Json.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tako::regress {

/// One child process to run: its arguments (argv[0] is the program) and where its
/// stdout and stderr go.
struct Job {
  std::vector<std::string> argv;
  std::filesystem::path stdoutPath;
  std::filesystem::path stderrPath;
  std::string label;  ///< shown in the progress display
};

/// How a job ended.
struct JobResult {
  int exitCode = -1;     ///< the child's exit code; −1 when it could not start or died on a signal
  double wallTimeS = 0.0;  ///< (s) from spawn to exit
  std::string startError;  ///< why it could not start (empty when it did)
};

/// Runs every job with at most `parallel` children at a time, in the order given
/// (callers put the longest first). `onDone(index, result)` runs in this thread as
/// each one finishes.
std::vector<JobResult> runJobs(const std::vector<Job>& jobs, int parallel,
                               const std::function<void(std::size_t, const JobResult&)>& onDone);

/// This program's own executable (for re-running itself as a worker).
std::filesystem::path selfExecutable();
/// The number of local cores (at least 1).
int localCores();

/// A progress bar on a terminal, one plain line per step otherwise; writes to stderr.
class Progress {
 public:
  Progress(std::string what, std::size_t total);
  /// One more item done; `line` says which and how it went.
  void step(const std::string& line);
  /// Clears the bar (on a terminal) before the caller prints its results.
  void finish();

 private:
  std::string m_what;
  std::size_t m_total;
  std::size_t m_done = 0;
  bool m_tty;
};

/// A run's time series: the CSV sim::run writes (docs/scenario-format.md), by column.
struct Trace {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  ///< numeric cells; a non-numeric cell (kite name, state) is NaN
  /// The column's index, or −1 when absent.
  int column(const std::string& name) const;
  /// One column's values for the rows of kite `kiteIndex` (the kite_index column), with
  /// their times (t_s). Empty when a column is missing.
  void series(int kiteIndex, const std::string& name, std::vector<double>& timesS, std::vector<double>& values) const;
  /// The number of kites (largest kite_index + 1).
  int kiteCount() const;
};

/// Reads a trace CSV. Errors name the file and the line.
Result<Trace> readTrace(const std::filesystem::path& path);
/// Writes `columns` of `trace`, keeping only rows whose time is a multiple of `intervalS`
/// (to within half a step), with `significantDigits` digits; written to a temporary file
/// and renamed into place by the caller (see writeFileAtomically).
std::string formatTrace(const Trace& trace, const std::vector<std::string>& columns, double intervalS, int significantDigits);

/// Writes `text` to `path` through a temporary file in the same folder and a rename, so
/// the file is either the old one or the whole new one.
Status writeFileAtomically(const std::filesystem::path& path, const std::string& text);
/// Reads a whole file.
Result<std::string> readFile(const std::filesystem::path& path);

/// A flattened JSON document: "kites[0].altitude_mean_m" → its value (scalars only),
/// in document order.
using FlatJson = std::vector<std::pair<std::string, json::Json>>;
FlatJson flatten(const json::Json& document);
/// The metric's last field name without indices: "kites[0].final_position_m[1]" → "final_position_m".
std::string leafName(const std::string& key);

/// An inclusive range a:b:step, or one value. Errors: not numbers, step ≤ 0, b < a
/// (reversed), more than `maxPoints` points. `what` names the option in errors.
Result<std::vector<double>> parseRange(const std::string& text, const std::string& what, std::size_t maxPoints = 200);

/// Shell-style patterns (* ? [..]), comma-separated; true when `name` matches any.
/// An empty pattern list matches everything.
bool matchesFilter(const std::string& name, const std::string& patterns);

/// A line in a plot.
struct PlotSeries {
  std::vector<double> xs, ys;
  std::uint32_t rgb = 0x1f77b4;  ///< colour, 0xRRGGBB
  bool dashed = false;
  std::string label;             ///< drawn in the legend
};
/// A line plot written as PNG (stb_image_write): axes with ticks, labels and a legend.
struct Plot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  int widthPx = 720, heightPx = 360;
  /// Draws a marker (a small square) at every point as well as the line (for sweeps).
  bool markers = false;
};
Status writePlotPng(const Plot& plot, const std::filesystem::path& path);

/// A short description of the machine and build, for reports: CPU model, cores,
/// kernel, compiler, build type.
json::OrderedJson machineDescription();

/// The current UTC time as "YYYY-MM-DD HH:MM UTC".
std::string utcNow();

}  // namespace tako::regress
