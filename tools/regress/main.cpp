// tako-regress: every scenario (content/scenarios/*.json) and match
// (content/matches/*.json) against its golden values (tests/golden/), twice, to check
// the physics has not moved and the run is deterministic. docs/regress.md is the manual.
//   tako-regress [--filter PATTERNS] [-j N] [--update-golden] [--report DIR] [--json FILE]
//                [--golden DIR] [--root DIR] [--keep-work]
// Test-only options (tests/regress use them to check that regressions are caught):
//   --test-mass-scale X        every kite's mass × X in every run (a perturbed physics)
//   --test-perturb-second-run  the second run's kite masses × (1 + 1e-9) (a non-deterministic run)
// Exit codes: 0 everything passed; 1 a regression, a non-deterministic or failed run, or a
// missing golden; 2 bad arguments or a golden/tolerance file that cannot be used.

#include "tako/assets/ScenarioLoader.h"
#include "tako/regress/Golden.h"
#include "tako/regress/Support.h"
#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace tako;
using namespace tako::regress;

namespace {

constexpr double kRunTraceIntervalS = 0.1;     // the runs' series: fine enough for plots
constexpr double kGoldenTraceIntervalS = 0.5;  // the golden series: compact, still shows every transient
const std::vector<std::string> kGoldenTraceColumns = {"t_s", "kite_index", "altitude_m", "elevation_deg", "tension_hand_N"};
constexpr double kPerturbSecondRunMassScale = 1.0 + 1e-9;

int usage(const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "tako regress: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: tako regress [--filter PATTERNS] [-j N] [--update-golden] [--report DIR] [--json FILE]\n"
               "                    [--golden DIR] [--root DIR] [--keep-work]\n"
               "  PATTERNS: comma-separated shell patterns on scenario names, e.g. 'steady-*,gale'\n");
  return 2;
}

// ---- the worker: one scenario run in its own process ----

// Scales every kite's own mass (sail, spars, tails), not its line: a physics change that
// a regression run must notice.
void scaleKiteMasses(sim::WorldDef& def, double scale) {
  for (aero::KiteDef& k : def.kites) {
    k.arealDensityKgM2 *= scale;
    k.frame.linearDensityKgPerM *= scale;
    for (aero::TailDef& t : k.tails) t.massKg *= scale;
  }
}

int worker(const std::string& scenario, const std::string& tracePath, double massScale) {
  auto def = assets::loadWorldDef(scenario);
  if (!def.ok()) {
    std::fprintf(stderr, "%s\n", def.error().describe().c_str());
    return 2;
  }
  if (massScale != 1.0) scaleKiteMasses(*def, massScale);
  auto world = sim::World::create(*def);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().describe().c_str());
    return 2;
  }
  std::ofstream trace(tracePath, std::ios::trunc);
  if (!trace) {
    std::fprintf(stderr, "%s: cannot open the trace for writing\n", tracePath.c_str());
    return 2;
  }
  sim::RunOptions options;
  options.trace = &trace;
  options.traceIntervalS = kRunTraceIntervalS;
  const sim::RunSummary summary = sim::run(**world, options);
  std::cout << summary.toJson().dump(2) << '\n';
  return summary.status == sim::RunStatus::Ok ? 0 : 1;
}

// ---- the suite ----

struct Entry {
  std::string name;          // the file's stem
  fs::path file;             // the scenario or match file
  std::string relative;      // as written in goldens: relative to the root
  bool isMatch = false;
  double expectedCost = 0.0; // duration × kites, to start the longest first
  std::optional<Golden> golden;
  fs::path goldenPath, goldenTracePath;
  // Results of the two runs.
  struct Run {
    int exitCode = -1;
    double wallTimeS = 0.0;
    std::optional<json::Json> summary;
    std::string error;
    fs::path trace;
  } runs[2];
  std::vector<MetricRow> rows;
  std::vector<std::string> problems;  // failures that are not a metric (run failed, hash, golden)
  bool deterministic = false;
  bool passed() const {
    if (!problems.empty()) return false;
    for (const MetricRow& r : rows)
      if (r.verdict == Verdict::Fail || r.verdict == Verdict::Missing) return false;
    return true;
  }
};

double expectedCost(const fs::path& file) {
  auto doc = json::parseFile(file);
  if (!doc.ok() || !doc->is_object()) return 1e9;  // unreadable: run it first so its error shows early
  const double duration = doc->contains("duration_s") && (*doc)["duration_s"].is_number() ? (*doc)["duration_s"].get<double>() : 60.0;
  const double kites = doc->contains("kites") && (*doc)["kites"].is_array() ? static_cast<double>(std::max<std::size_t>(1, (*doc)["kites"].size())) : 1.0;
  return duration * kites;
}

std::string firstLines(const std::string& text, std::size_t maxLines) {
  std::stringstream s(text);
  std::string line, out;
  for (std::size_t i = 0; i < maxLines && std::getline(s, line); ++i) out += (out.empty() ? "" : " | ") + line;
  return out;
}

std::string hashOf(const Entry::Run& r) {
  if (!r.summary || !r.summary->contains("state_hash") || !(*r.summary)["state_hash"].is_string()) return "";
  return (*r.summary)["state_hash"].get<std::string>();
}

// ---- output ----

struct Options {
  std::string filter;
  int jobs = 0;
  bool updateGolden = false;
  std::string reportDir, jsonPath;
  fs::path goldenDir, root;
  bool keepWork = false;
  double testMassScale = 1.0;
  bool testPerturbSecondRun = false;
};

void printTable(const std::vector<Entry>& entries) {
  std::printf("%-22s %-36s %14s %14s %12s %12s  %s\n", "scenario", "metric", "golden", "got", "diff", "allowed", "verdict");
  for (const Entry& e : entries) {
    for (const MetricRow& r : e.rows) {
      char diff[32] = "", allowed[32] = "";
      if (std::isfinite(r.difference)) std::snprintf(diff, sizeof diff, "%+.3g", r.difference);
      if (r.golden.is_number() && r.got.is_number()) std::snprintf(allowed, sizeof allowed, "%.3g", r.allowed);
      std::printf("%-22s %-36s %14s %14s %12s %12s  %s\n", e.name.c_str(), r.metric.c_str(),
                  r.verdict == Verdict::New ? "-" : formatValue(r.golden).c_str(),
                  r.verdict == Verdict::Missing ? "-" : formatValue(r.got).c_str(), diff, allowed, verdictName(r.verdict));
    }
    for (const std::string& p : e.problems) std::printf("%-22s %-36s %14s %14s %12s %12s  %s\n", e.name.c_str(), "-", "", "", "", "", p.c_str());
  }
}

json::OrderedJson resultsJson(const std::vector<Entry>& entries) {
  json::OrderedJson out = json::OrderedJson::object();
  out["machine"] = machineDescription();
  json::OrderedJson list = json::OrderedJson::array();
  for (const Entry& e : entries) {
    json::OrderedJson j = json::OrderedJson::object();
    j["scenario"] = e.name;
    j["passed"] = e.passed();
    j["deterministic"] = e.deterministic;
    j["hashes"] = json::OrderedJson::array({hashOf(e.runs[0]), hashOf(e.runs[1])});
    j["problems"] = e.problems;
    json::OrderedJson rows = json::OrderedJson::array();
    for (const MetricRow& r : e.rows) {
      json::OrderedJson row = json::OrderedJson::object();
      row["metric"] = r.metric;
      row["golden"] = json::OrderedJson::parse(r.golden.dump());
      row["got"] = json::OrderedJson::parse(r.got.dump());
      row["difference"] = std::isfinite(r.difference) ? json::OrderedJson(r.difference) : json::OrderedJson(nullptr);
      row["allowed"] = r.allowed;
      row["verdict"] = verdictName(r.verdict);
      rows.push_back(std::move(row));
    }
    j["metrics"] = std::move(rows);
    list.push_back(std::move(j));
  }
  out["scenarios"] = std::move(list);
  return out;
}

// Plots one quantity of every kite of a scenario: the golden run dashed, this run solid.
Status plotQuantity(const Entry& e, const std::optional<Trace>& golden, const std::optional<Trace>& got,
                    const std::string& column, const std::string& label, const fs::path& png) {
  static const std::uint32_t kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b};
  Plot plot;
  plot.title = e.name + ": " + label + " over time (dashed: golden, solid: this run)";
  plot.xLabel = "time (s)";
  plot.yLabel = label;
  const int kites = std::max(golden ? golden->kiteCount() : 0, got ? got->kiteCount() : 0);
  for (int k = 0; k < kites; ++k) {
    const std::uint32_t colour = kColours[static_cast<std::size_t>(k) % 6];
    if (golden) {
      PlotSeries s;
      golden->series(k, column, s.xs, s.ys);
      s.rgb = colour;
      s.dashed = true;
      s.label = "kite " + std::to_string(k) + " golden";
      if (!s.xs.empty()) plot.series.push_back(std::move(s));
    }
    if (got) {
      PlotSeries s;
      got->series(k, column, s.xs, s.ys);
      s.rgb = colour;
      s.label = "kite " + std::to_string(k) + " this run";
      if (!s.xs.empty()) plot.series.push_back(std::move(s));
    }
  }
  return writePlotPng(plot, png);
}

Status writeReport(const std::vector<Entry>& entries, const Options& opt, const std::vector<std::string>& globalProblems) {
  const fs::path dir(opt.reportDir);
  std::error_code ec;
  fs::create_directories(dir / "plots", ec);
  if (ec) return makeError(dir.string(), "", "cannot create the report folder: " + ec.message());
  std::ostringstream md;
  std::size_t failed = 0;
  for (const Entry& e : entries) failed += e.passed() ? 0 : 1;
  md << "# Physics regression report\n\n" << utcNow() << " — " << entries.size() << " scenario(s), " << failed
     << " failed.\n\nMachine: `" << machineDescription().dump() << "`\n\n";
  for (const std::string& p : globalProblems) md << "- **" << p << "**\n";
  md << "\n| scenario | verdict | deterministic | hash (run 1) | wall time (s) | regressions |\n|---|---|---|---|---|---|\n";
  for (const Entry& e : entries) {
    std::size_t bad = 0;
    for (const MetricRow& r : e.rows) bad += (r.verdict == Verdict::Fail || r.verdict == Verdict::Missing) ? 1 : 0;
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.1f", e.runs[0].wallTimeS);
    md << "| [" << e.name << "](#" << e.name << ") | " << (e.passed() ? "pass" : "**FAIL**") << " | "
       << (e.deterministic ? "yes" : "**no**") << " | `" << hashOf(e.runs[0]) << "` | " << wall << " | " << bad << " |\n";
  }
  for (const Entry& e : entries) {
    md << "\n## " << e.name << "\n\n`" << e.relative << "`";
    if (e.golden) md << " — golden written " << e.golden->updated << " (hash `" << e.golden->stateHash << "`)";
    md << "\n\n";
    for (const std::string& p : e.problems) md << "- **" << p << "**\n";
    std::optional<Trace> golden, got;
    // The golden trace only draws the dashed line: a missing or unreadable one is said
    // here, not counted as a regression (the metrics are the golden).
    if (!fs::exists(e.goldenTracePath)) {
      md << "- no golden trace (" << e.goldenTracePath.string() << "): plots show this run only\n";
    } else if (auto t = readTrace(e.goldenTracePath); t.ok()) {
      golden = std::move(*t);
    } else {
      md << "- golden trace unreadable: " << t.error().describe() << "\n";
    }
    if (!e.runs[0].trace.empty() && fs::exists(e.runs[0].trace))
      if (auto t = readTrace(e.runs[0].trace); t.ok()) got = std::move(*t);
    const int kites = std::max(golden ? golden->kiteCount() : 0, got ? got->kiteCount() : 0);
    if (kites == 0) md << "(no kite to plot)\n\n";
    if (kites > 0) {
      for (const auto& [column, label, file] : {std::tuple{"altitude_m", "altitude (m)", "altitude"},
                                                 std::tuple{"tension_hand_N", "tension at the hand (N)", "tension"},
                                                 std::tuple{"elevation_deg", "elevation (deg)", "elevation"}}) {
        const std::string png = e.name + "-" + file + ".png";
        TAKO_TRY(plotQuantity(e, golden, got, column, label, dir / "plots" / png));
        md << "![" << e.name << " " << file << "](plots/" << png << ")\n";
      }
      md << "\n";
    }
    md << "| metric | golden | got | diff | allowed | verdict |\n|---|---|---|---|---|---|\n";
    for (const MetricRow& r : e.rows) {
      char diff[32] = "", allowed[32] = "";
      if (std::isfinite(r.difference)) std::snprintf(diff, sizeof diff, "%+.3g", r.difference);
      if (r.golden.is_number() && r.got.is_number()) std::snprintf(allowed, sizeof allowed, "%.3g", r.allowed);
      const bool bad = r.verdict == Verdict::Fail || r.verdict == Verdict::Missing;
      md << "| " << r.metric << " | " << formatValue(r.golden) << " | " << formatValue(r.got) << " | " << diff << " | "
         << allowed << " | " << (bad ? "**" : "") << verdictName(r.verdict) << (bad ? "**" : "") << " |\n";
    }
  }
  return writeFileAtomically(dir / "report.md", md.str());
}

// Describes what --update-golden changes in one golden.
std::vector<std::string> describeChanges(const Entry& e, const FlatJson& metrics) {
  std::vector<std::string> lines;
  if (!e.golden) {
    lines.push_back(e.name + ": new golden with " + std::to_string(metrics.size()) + " metrics");
    return lines;
  }
  std::map<std::string, json::Json> old(e.golden->metrics.begin(), e.golden->metrics.end());
  std::set<std::string> seen;
  for (const auto& [k, v] : metrics) {
    seen.insert(k);
    auto it = old.find(k);
    if (it == old.end()) lines.push_back(e.name + ": " + k + " added = " + formatValue(v));
    else if (it->second != v) lines.push_back(e.name + ": " + k + " " + formatValue(it->second) + " -> " + formatValue(v));
  }
  for (const auto& [k, v] : e.golden->metrics)
    if (!seen.count(k)) lines.push_back(e.name + ": " + k + " removed (was " + formatValue(v) + ")");
  if (lines.empty()) lines.push_back(e.name + ": no metric changed" + (e.golden->stateHash == hashOf(e.runs[0]) ? "" : " (the state hash did)"));
  return lines;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  opt.root = TAKO_SOURCE_DIR;
  std::string workerScenario, workerTrace;
  bool workerMode = false;
  bool goldenGiven = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> std::optional<std::string> {
      if (i + 1 >= argc) return std::nullopt;
      (void)what;
      return std::string(argv[++i]);
    };
    auto number = [&](const std::string& text, double& out) {
      char* end = nullptr;
      out = std::strtod(text.c_str(), &end);
      return end != text.c_str() && *end == '\0' && std::isfinite(out);
    };
    std::optional<std::string> v;
    if (a == "--worker") { workerMode = true; if (!(v = next(a.c_str()))) return usage("--worker expects a scenario"); workerScenario = *v; }
    else if (a == "--trace") { if (!(v = next(a.c_str()))) return usage("--trace expects a file"); workerTrace = *v; }
    else if (a == "--filter") { if (!(v = next(a.c_str()))) return usage("--filter expects patterns"); opt.filter = *v; }
    else if (a == "-j" || a == "--jobs") {
      double n = 0;
      if (!(v = next(a.c_str())) || !number(*v, n) || n < 1 || n != std::floor(n)) return usage("-j expects a whole number ≥ 1");
      opt.jobs = static_cast<int>(n);
    }
    else if (a == "--update-golden") opt.updateGolden = true;
    else if (a == "--report") { if (!(v = next(a.c_str()))) return usage("--report expects a folder"); opt.reportDir = *v; }
    else if (a == "--json") { if (!(v = next(a.c_str()))) return usage("--json expects a file"); opt.jsonPath = *v; }
    else if (a == "--golden") { if (!(v = next(a.c_str()))) return usage("--golden expects a folder"); opt.goldenDir = *v; goldenGiven = true; }
    else if (a == "--root") { if (!(v = next(a.c_str()))) return usage("--root expects a folder"); opt.root = *v; }
    else if (a == "--keep-work") opt.keepWork = true;
    else if (a == "--test-mass-scale") {
      if (!(v = next(a.c_str())) || !number(*v, opt.testMassScale) || !(opt.testMassScale > 0.0)) return usage("--test-mass-scale expects a number > 0");
    }
    else if (a == "--test-perturb-second-run") opt.testPerturbSecondRun = true;
    else if (a == "-h" || a == "--help") { usage(""); return 0; }
    else return usage("unknown argument '" + a + "'");
  }
  if (workerMode) {
    if (workerTrace.empty()) return usage("--worker needs --trace FILE");
    return worker(workerScenario, workerTrace, opt.testMassScale);
  }
  if (!goldenGiven) opt.goldenDir = opt.root / "tests" / "golden";
  if (opt.jobs == 0) opt.jobs = localCores();
  // Rewriting every golden at once hides what changed: the names must be given.
  if (opt.updateGolden && opt.filter.empty())
    return usage("--update-golden rewrites only the scenarios named by --filter (use --filter '*' to rewrite all)");
  if (opt.updateGolden && (opt.testMassScale != 1.0 || opt.testPerturbSecondRun))
    return usage("--update-golden cannot be combined with the --test-* options");

  auto tolerances = loadTolerances(opt.goldenDir / "tolerances.json");
  if (!tolerances.ok()) {
    std::fprintf(stderr, "tako regress: %s\n", tolerances.error().describe().c_str());
    return 2;
  }

  // Discover the scenarios and matches by globbing, so new ones join without a list.
  std::vector<Entry> entries;
  for (const auto& [folder, isMatch] : {std::pair{"content/scenarios", false}, std::pair{"content/matches", true}}) {
    std::error_code ec;
    if (!fs::is_directory(opt.root / folder, ec)) continue;
    for (const auto& f : fs::directory_iterator(opt.root / folder)) {
      if (f.path().extension() != ".json") continue;
      const std::string name = f.path().stem().string();
      if (!matchesFilter(name, opt.filter)) continue;
      Entry e;
      e.name = name;
      e.file = f.path();
      e.relative = std::string(folder) + "/" + f.path().filename().string();
      e.isMatch = isMatch;
      e.expectedCost = expectedCost(f.path());
      e.goldenPath = opt.goldenDir / (name + ".json");
      e.goldenTracePath = opt.goldenDir / (name + ".trace.csv");
      entries.push_back(std::move(e));
    }
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.name < b.name; });
  for (std::size_t i = 1; i < entries.size(); ++i)
    if (entries[i].name == entries[i - 1].name) {
      std::fprintf(stderr, "tako regress: %s and %s have the same name; goldens are per name\n",
                   entries[i - 1].relative.c_str(), entries[i].relative.c_str());
      return 2;
    }

  // Goldens: each existing one must parse, and every golden must belong to a scenario.
  std::vector<std::string> configErrors;
  std::set<std::string> known;
  for (const Entry& e : entries) known.insert(e.name);
  for (Entry& e : entries) {
    if (!fs::exists(e.goldenPath)) continue;
    auto g = loadGolden(e.goldenPath);
    if (!g.ok()) configErrors.push_back(g.error().describe());
    else e.golden = std::move(*g);
  }
  {
    std::error_code ec;
    if (fs::is_directory(opt.goldenDir, ec)) {
      for (const auto& f : fs::directory_iterator(opt.goldenDir)) {
        const std::string fname = f.path().filename().string();
        if (f.path().extension() != ".json" || fname == "tolerances.json") continue;
        const std::string name = f.path().stem().string();
        if (!matchesFilter(name, opt.filter) || known.count(name)) continue;
        configErrors.push_back(f.path().string() + ": golden for a scenario that no longer exists (no content/scenarios/" + name +
                               ".json or content/matches/" + name + ".json); delete it or restore the scenario");
      }
    }
  }
  if (!configErrors.empty()) {
    for (const std::string& m : configErrors) std::fprintf(stderr, "tako regress: %s\n", m.c_str());
    return 2;
  }
  if (entries.empty()) {
    std::fprintf(stderr, "tako regress: no scenario matches '%s'\n", opt.filter.c_str());
    return 2;
  }

  // The work folder holds each run's summary, stderr and trace.
  std::string pattern = (fs::temp_directory_path() / "tako-regress-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) {
    std::fprintf(stderr, "tako regress: cannot create a work folder in %s\n", fs::temp_directory_path().c_str());
    return 2;
  }
  const fs::path work(pattern);
  const fs::path self = selfExecutable();
  const fs::path simExe = self.parent_path() / "tako-sim";

  // Two runs per scenario, the most expensive first so the cores stay busy to the end.
  std::vector<std::size_t> order(entries.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return entries[a].expectedCost > entries[b].expectedCost; });
  std::vector<Job> jobs;
  std::vector<std::pair<std::size_t, int>> jobOwner;
  for (std::size_t i : order) {
    Entry& e = entries[i];
    for (int r = 0; r < 2; ++r) {
      const std::string stem = e.name + "." + std::to_string(r + 1);
      e.runs[r].trace = work / (stem + ".csv");
      Job j;
      if (e.isMatch) {
        // Matches run by the same runner as `./tako sim`, whose summary carries their events.
        j.argv = {simExe.string(), e.file.string(), "--out", e.runs[r].trace.string(), "--trace-interval", std::to_string(kRunTraceIntervalS)};
      } else {
        double scale = opt.testMassScale;
        if (r == 1 && opt.testPerturbSecondRun) scale *= kPerturbSecondRunMassScale;
        char s[64];
        std::snprintf(s, sizeof s, "%.17g", scale);
        j.argv = {self.string(), "--worker", e.file.string(), "--trace", e.runs[r].trace.string(), "--test-mass-scale", s};
      }
      j.stdoutPath = work / (stem + ".json");
      j.stderrPath = work / (stem + ".err");
      j.label = e.name + " run " + std::to_string(r + 1);
      jobs.push_back(std::move(j));
      jobOwner.emplace_back(i, r);
    }
  }
  if ((opt.testMassScale != 1.0 || opt.testPerturbSecondRun))
    for (const Entry& e : entries)
      if (e.isMatch) {
        std::fprintf(stderr, "tako regress: the --test-* options apply to scenarios only (%s is a match)\n", e.name.c_str());
        return 2;
      }

  Progress progress("regress", jobs.size());
  runJobs(jobs, opt.jobs, [&](std::size_t index, const JobResult& r) {
    auto [ei, run] = jobOwner[index];
    Entry::Run& out = entries[ei].runs[run];
    out.exitCode = r.exitCode;
    out.wallTimeS = r.wallTimeS;
    if (!r.startError.empty()) out.error = r.startError;
    char line[256];
    std::snprintf(line, sizeof line, "%s (%.1f s, exit %d)", jobs[index].label.c_str(), r.wallTimeS, r.exitCode);
    progress.step(line);
  });
  progress.finish();

  // Read each run; an exit code of 2 means the scenario could not be built at all.
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Entry& e = entries[i];
    for (int r = 0; r < 2; ++r) {
      Entry::Run& run = e.runs[r];
      const std::string stem = e.name + "." + std::to_string(r + 1);
      if (run.error.empty() && run.exitCode != 0 && run.exitCode != 1) {
        auto err = readFile(work / (stem + ".err"));
        run.error = "run " + std::to_string(r + 1) + " failed (exit " + std::to_string(run.exitCode) + "): " + (err.ok() ? firstLines(*err, 3) : "");
      }
      if (run.error.empty()) {
        auto doc = json::parseFile(work / (stem + ".json"));
        if (!doc.ok()) run.error = "run " + std::to_string(r + 1) + ": unreadable summary: " + doc.error().describe();
        else run.summary = std::move(*doc);
      }
      if (!run.error.empty()) e.problems.push_back(run.error);
    }
    if (e.runs[0].summary && e.runs[1].summary) {
      const std::string h1 = hashOf(e.runs[0]), h2 = hashOf(e.runs[1]);
      e.deterministic = !h1.empty() && h1 == h2;
      if (!e.deterministic) e.problems.push_back("NON-DETERMINISTIC: state hash " + h1 + " on run 1, " + h2 + " on run 2");
      const json::Json& s = *e.runs[0].summary;
      if (s.contains("status") && s["status"] != "ok")
        e.problems.push_back("run ended with status " + s["status"].dump() + (s.contains("message") ? ": " + s["message"].dump() : ""));
    }
    if (!e.golden) {
      if (!opt.updateGolden)
        e.problems.push_back("no golden: " + e.goldenPath.string() + " is missing; write it with ./tako regress --update-golden --filter " + e.name);
    } else if (e.runs[0].summary) {
      e.rows = compare(*e.golden, summaryMetrics(*e.runs[0].summary, *tolerances), *tolerances);
    }
  }

  printTable(entries);
  std::size_t failed = 0;
  for (const Entry& e : entries) failed += e.passed() ? 0 : 1;
  std::vector<std::string> globalProblems;
  if (opt.testMassScale != 1.0 || opt.testPerturbSecondRun) globalProblems.push_back("test-only perturbation active");

  int exitCode = 0;
  if (opt.updateGolden) {
    // All or nothing: a golden is only written from runs that finished ok, twice, with
    // the same hash; if any selected scenario cannot give one, nothing is written.
    std::vector<std::string> blockers;
    for (const Entry& e : entries) {
      const bool ok = e.runs[0].summary && e.runs[1].summary && e.deterministic && (*e.runs[0].summary)["status"] == "ok";
      if (!ok) blockers.push_back(e.name + ": " + (e.problems.empty() ? std::string("run failed") : e.problems.front()));
    }
    if (!blockers.empty()) {
      for (const std::string& b : blockers) std::fprintf(stderr, "tako regress: cannot update the golden of %s\n", b.c_str());
      std::fprintf(stderr, "tako regress: no golden written\n");
      exitCode = 1;
    } else {
      std::error_code ec;
      fs::create_directories(opt.goldenDir, ec);
      std::vector<std::pair<fs::path, std::string>> files;
      for (const Entry& e : entries) {
        Golden g;
        g.scenario = e.name;
        g.source = e.relative;
        g.updated = utcNow();
        g.stateHash = hashOf(e.runs[0]);
        g.build = machineDescription();
        g.build.erase("load_average");
        g.metrics = summaryMetrics(*e.runs[0].summary, *tolerances);
        if (e.golden) g.overrides = e.golden->overrides;  // a scenario's declared tolerances survive an update
        auto trace = readTrace(e.runs[0].trace);
        if (!trace.ok()) {
          std::fprintf(stderr, "tako regress: %s; no golden written\n", trace.error().describe().c_str());
          return 1;
        }
        for (const std::string& line : describeChanges(e, g.metrics)) std::printf("updated %s\n", line.c_str());
        files.emplace_back(e.goldenPath, formatGolden(g));
        files.emplace_back(e.goldenTracePath, formatTrace(*trace, kGoldenTraceColumns, kGoldenTraceIntervalS, 6));
      }
      for (const auto& [path, text] : files) {
        if (Status s = writeFileAtomically(path, text); !s.ok()) {
          std::fprintf(stderr, "tako regress: %s\n", s.error().describe().c_str());
          return 1;
        }
      }
      std::printf("wrote %zu golden file(s) in %s\n", files.size(), opt.goldenDir.c_str());
    }
  } else {
    exitCode = failed == 0 ? 0 : 1;
  }

  std::printf("%zu scenario(s): %zu passed, %zu failed%s\n", entries.size(), entries.size() - failed, failed,
              opt.updateGolden ? " (before the update)" : "");
  for (const Entry& e : entries)
    if (!e.passed())
      for (const MetricRow& r : e.rows)
        if (r.verdict == Verdict::Fail || r.verdict == Verdict::Missing)
          std::printf("  %s: %s %s (golden %s, got %s)\n", e.name.c_str(), r.metric.c_str(), verdictName(r.verdict),
                      formatValue(r.golden).c_str(), formatValue(r.got).c_str());
  for (const Entry& e : entries)
    for (const std::string& p : e.problems) std::printf("  %s: %s\n", e.name.c_str(), p.c_str());

  if (!opt.reportDir.empty()) {
    if (Status s = writeReport(entries, opt, globalProblems); !s.ok()) {
      std::fprintf(stderr, "tako regress: %s\n", s.error().describe().c_str());
      exitCode = exitCode == 0 ? 2 : exitCode;
    } else {
      std::printf("report: %s\n", (fs::path(opt.reportDir) / "report.md").c_str());
    }
  }
  if (!opt.jsonPath.empty()) {
    if (Status s = writeFileAtomically(opt.jsonPath, resultsJson(entries).dump(2) + "\n"); !s.ok()) {
      std::fprintf(stderr, "tako regress: %s\n", s.error().describe().c_str());
      exitCode = exitCode == 0 ? 2 : exitCode;
    }
  }
  if (!opt.keepWork) {
    std::error_code ec;
    fs::remove_all(work, ec);
  } else {
    std::printf("work folder kept: %s\n", work.c_str());
  }
  return exitCode;
}
