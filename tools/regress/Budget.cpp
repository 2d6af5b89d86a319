// tako-budget: merges the benchmark results of `./tako bench` (out/bench/NAME.json) into
// one file with the machine's description, and checks each target of the budget
// (docs/bench/budget.json): met, not met, or not measured.
//   tako-budget [--budget FILE] [--results DIR] [--out FILE] [--strict]
// Exit codes: 0 done (with --strict: and every measured target met); 1 with --strict, a
// target not met; 2 bad arguments or a budget file that cannot be used.

#include "tako/core/Json.h"
#include "tako/regress/Support.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace tako;
using namespace tako::regress;

namespace {

int usage(const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "tako bench: %s\n", message.c_str());
  std::fprintf(stderr, "usage: tako-budget [--budget FILE] [--results DIR] [--out FILE] [--strict]\n");
  return 2;
}

struct Target {
  std::string id, what, bench, benchmark, relativeTo, field, unit, note;
  std::int64_t issue = 0;
  std::optional<double> max, min;
};

Result<std::vector<Target>> loadBudget(const fs::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  std::vector<Target> targets;
  if (auto root = reader.root()) {
    std::string description;
    root->optString("description", description);
    root->array("targets", [&](const json::Value& v, std::size_t) {
      auto o = v.asObject();
      if (!o) return;
      Target t;
      o->string("id", t.id);
      o->integer("issue", t.issue, 1, 1000);
      o->string("what", t.what);
      o->optString("bench", t.bench);
      o->optString("benchmark", t.benchmark);
      o->optString("relative_to", t.relativeTo);
      o->string("field", t.field);
      o->string("unit", t.unit);
      o->optString("note", t.note);
      double x = 0.0;
      if (o->optNumber("max", x)) t.max = x;
      if (o->optNumber("min", x)) t.min = x;
      if (t.max.has_value() == t.min.has_value()) o->fail("max", "give exactly one of max and min");
      // A JSON pointer reads a bench's own JSON; anything else is a Google Benchmark field.
      if (t.benchmark.empty() && (t.field.empty() || t.field[0] != '/'))
        o->fail("field", "without a benchmark, the field must be a JSON pointer such as /servo_period_ms/p99");
      for (const std::string* re : {&t.benchmark, &t.relativeTo}) {
        try {
          std::regex check(*re);
        } catch (const std::regex_error&) {
          o->fail(re == &t.benchmark ? "benchmark" : "relative_to", "is not a valid regular expression");
        }
      }
      for (const Target& other : targets)
        if (other.id == t.id) o->fail("id", "\"" + t.id + "\" appears twice");
      targets.push_back(std::move(t));
    });
  }
  TAKO_TRY(reader.finish());
  return targets;
}

// Seconds per unit for Google Benchmark's time units.
std::optional<double> secondsPer(const std::string& unit) {
  if (unit == "ns") return 1e-9;
  if (unit == "us") return 1e-6;
  if (unit == "ms") return 1e-3;
  if (unit == "s") return 1.0;
  return std::nullopt;
}

// The entry of the first benchmark matching `pattern`: the median aggregate if there
// are repetitions, else the mean, else the plain run.
const json::Json* findBenchmark(const json::Json& doc, const std::string& pattern) {
  if (!doc.contains("benchmarks") || !doc["benchmarks"].is_array()) return nullptr;
  const std::regex re(pattern, std::regex::icase);
  const json::Json* plain = nullptr;
  const json::Json* mean = nullptr;
  for (const json::Json& b : doc["benchmarks"]) {
    const std::string name = b.value("run_name", b.value("name", ""));
    if (!std::regex_search(name, re)) continue;
    const std::string aggregate = b.value("aggregate_name", "");
    if (aggregate == "median") return &b;
    if (aggregate == "mean" && mean == nullptr) mean = &b;
    if (aggregate.empty() && plain == nullptr) plain = &b;
  }
  return mean != nullptr ? mean : plain;
}

struct Measured {
  std::optional<double> value;  // in the target's unit
  std::string from;             // which benchmark and file
  std::string why;              // why it was not measured
};

// One field of one Google Benchmark entry in `unit` (times converted; counters as they are).
std::optional<double> benchmarkField(const json::Json& b, const std::string& field, const std::string& unit) {
  if (!b.contains(field) || !b[field].is_number()) return std::nullopt;
  double v = b[field].get<double>();
  if (field == "real_time" || field == "cpu_time") {
    auto from = secondsPer(b.value("time_unit", "ns"));
    auto to = secondsPer(unit);
    if (!from) return std::nullopt;
    if (to) v = v * *from / *to;
  }
  return v;
}

// Google Benchmark writes a bare NaN for an aggregate it cannot form (the coefficient of
// variation of a counter whose mean is 0, such as gl_errors), which is not JSON. Those
// values are read as null, so the file's measurements still count; nothing else changes.
Result<json::Json> readBenchResults(const fs::path& path) {
  std::error_code ec;
  const auto bytes = fs::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return makeError(path.string(), "", "cannot be opened");
  std::string text(static_cast<std::size_t>(bytes), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) return makeError(path.string(), "", "cannot be read");
  static const std::regex bareNaN(R"((:\s*)-?(nan|NaN|inf|Infinity)(\s*[,}\]]))");
  text = std::regex_replace(text, bareNaN, "$1null$3");
  return json::parseText(text, path.string());
}

Measured measure(const Target& t, const std::map<std::string, json::Json>& results) {
  Measured m;
  std::vector<std::pair<std::string, const json::Json*>> docs;
  for (const auto& [name, doc] : results)
    if (t.bench.empty() || name == t.bench) docs.emplace_back(name, &doc);
  if (docs.empty()) {
    m.why = "no results for tako-bench-" + t.bench + " (not built yet, or not run)";
    return m;
  }
  for (const auto& [name, doc] : docs) {
    if (t.benchmark.empty()) {
      // A bench with its own JSON layout: a JSON pointer into it.
      try {
        const json::Json& v = doc->at(json::Json::json_pointer(t.field));
        if (v.is_number()) {
          m.value = v.get<double>();
          m.from = name + ".json " + t.field;
          return m;
        }
      } catch (const std::exception&) {
      }
      continue;
    }
    const json::Json* b = findBenchmark(*doc, t.benchmark);
    if (b == nullptr) continue;
    auto v = benchmarkField(*b, t.field, t.unit);
    if (!v) { m.why = name + ".json: " + b->value("name", "") + " has no numeric field " + t.field; return m; }
    m.from = name + ".json " + b->value("name", "");
    if (!t.relativeTo.empty()) {
      const json::Json* ref = findBenchmark(*doc, t.relativeTo);
      auto r = ref != nullptr ? benchmarkField(*ref, t.field, t.unit) : std::nullopt;
      if (!r || !(*v > 0.0)) { m.why = name + ".json: no " + t.relativeTo + " to compare with"; return m; }
      m.value = *r / *v;
      m.from += " vs " + ref->value("name", "");
    } else {
      m.value = v;
    }
    return m;
  }
  m.why = "no benchmark matching \"" + (t.benchmark.empty() ? t.field : t.benchmark) + "\" in " +
          (t.bench.empty() ? std::string("any result") : t.bench + ".json");
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path budgetPath = fs::path(TAKO_SOURCE_DIR) / "docs" / "bench" / "budget.json";
  fs::path resultsDir = fs::path(TAKO_SOURCE_DIR) / "out" / "bench";
  fs::path outPath;
  bool strict = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--budget" && i + 1 < argc) budgetPath = argv[++i];
    else if (a == "--results" && i + 1 < argc) resultsDir = argv[++i];
    else if (a == "--out" && i + 1 < argc) outPath = argv[++i];
    else if (a == "--strict") strict = true;
    else if (a == "-h" || a == "--help") { usage(""); return 0; }
    else return usage("unknown argument '" + a + "'");
  }
  if (outPath.empty()) outPath = resultsDir / "all.json";
  auto targets = loadBudget(budgetPath);
  if (!targets.ok()) {
    std::fprintf(stderr, "tako bench: %s\n", targets.error().describe().c_str());
    return 2;
  }

  // Every bench's result file (not our own merged one); an unreadable one is reported.
  std::map<std::string, json::Json> results;
  std::error_code ec;
  if (fs::is_directory(resultsDir, ec))
    for (const auto& f : fs::directory_iterator(resultsDir)) {
      if (f.path().extension() != ".json" || f.path() == outPath) continue;
      auto doc = readBenchResults(f.path());
      if (!doc.ok()) {
        std::fprintf(stderr, "tako bench: %s (skipped)\n", doc.error().describe().c_str());
        continue;
      }
      results[f.path().stem().string()] = std::move(*doc);
    }

  json::OrderedJson out = json::OrderedJson::object();
  out["date"] = utcNow();
  out["machine"] = machineDescription();
  json::OrderedJson budget = json::OrderedJson::array();
  int notMet = 0;
  std::printf("%-18s %-5s %-60s %12s %12s  %s\n", "target", "issue", "what", "measured", "budget", "verdict");
  for (const Target& t : *targets) {
    const Measured m = measure(t, results);
    std::string verdict = "not measured";
    if (m.value) {
      const bool ok = t.max ? *m.value <= *t.max : *m.value >= *t.min;
      verdict = ok ? "met" : "NOT MET";
      notMet += ok ? 0 : 1;
    }
    char measured[48] = "-", limit[48];
    if (m.value) std::snprintf(measured, sizeof measured, "%.4g %s", *m.value, t.unit.c_str());
    std::snprintf(limit, sizeof limit, "%s %.4g %s", t.max ? "<=" : ">=", t.max ? *t.max : *t.min, t.unit.c_str());
    std::printf("%-18s %-5lld %-60.60s %12s %12s  %s\n", t.id.c_str(), static_cast<long long>(t.issue), t.what.c_str(), measured, limit,
                verdict.c_str());
    if (!m.value) std::printf("%-18s       (%s)\n", "", m.why.c_str());
    json::OrderedJson j = {{"id", t.id}, {"issue", t.issue}, {"what", t.what}, {"unit", t.unit},
                           {"limit", t.max ? *t.max : *t.min}, {"comparison", t.max ? "<=" : ">="},
                           {"measured", m.value ? json::OrderedJson(*m.value) : json::OrderedJson(nullptr)},
                           {"from", m.from}, {"verdict", verdict}};
    if (!m.value) j["why"] = m.why;
    budget.push_back(std::move(j));
  }
  out["budget"] = std::move(budget);
  json::OrderedJson all = json::OrderedJson::object();
  for (const auto& [name, doc] : results) all[name] = json::OrderedJson::parse(doc.dump());
  out["results"] = std::move(all);
  fs::create_directories(outPath.parent_path(), ec);
  if (Status s = writeFileAtomically(outPath, out.dump(2) + "\n"); !s.ok()) {
    std::fprintf(stderr, "tako bench: %s\n", s.error().describe().c_str());
    return 2;
  }
  std::printf("wrote %s\n", outPath.c_str());
  return strict && notMet > 0 ? 1 : 0;
}
