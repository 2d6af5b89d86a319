#include "tako/regress/Golden.h"

#include <cmath>
#include <cstdio>

namespace tako::regress {
namespace {

// A tolerance object {"abs", "rel", "reason"}: both bounds ≥ 0 and a reason that is
// not empty, since a tolerance nobody can explain cannot be reviewed.
void readTolerance(json::Object o, Tolerance& t, const std::string& file) {
  o.number("abs", t.absolute, json::Range::atLeast(0.0));
  o.number("rel", t.relative, json::Range::atLeast(0.0));
  o.string("reason", t.reason);
  if (o.has("reason") && t.reason.empty()) o.fail("reason", "must say why the tolerance is this wide");
  t.declaredIn = file + ": " + o.path();
}

// Every member of an object field whose keys are free (metric names), each an object.
void readToleranceMap(json::Object parent, std::string_view key, std::map<std::string, Tolerance>& out, const std::string& file) {
  auto field = parent.optValue(key);
  if (!field) return;
  auto obj = field->asObject();
  if (!obj) return;
  for (auto it = field->raw().begin(); it != field->raw().end(); ++it) {
    auto item = obj->object(it.key());
    if (item) readTolerance(*item, out[it.key()], file);
  }
}

}  // namespace

Result<ToleranceTable> loadTolerances(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  ToleranceTable table;
  auto root = reader.root();
  if (root) {
    std::string description;
    root->optString("description", description);
    readToleranceMap(*root, "metrics", table.byField, path.string());
    if (auto fallback = root->object("default")) readTolerance(*fallback, table.fallback, path.string());
    if (auto ignore = root->optValue("ignore")) {
      if (auto obj = ignore->asObject()) {
        for (auto it = ignore->raw().begin(); it != ignore->raw().end(); ++it) {
          std::string why;
          obj->string(it.key(), why);
          if (why.empty()) obj->fail(it.key(), "must say why the field is not compared");
          table.ignored[it.key()] = why;
        }
      }
    }
  }
  TAKO_TRY(reader.finish());
  return table;
}

Result<Golden> loadGolden(const std::filesystem::path& path) {
  auto doc = json::parseFile(path);
  if (!doc.ok()) return doc.error();
  json::Reader reader(*doc, path.string());
  Golden g;
  auto root = reader.root();
  if (root) {
    root->string("scenario", g.scenario);
    root->string("source", g.source);
    root->optString("updated", g.updated);
    root->optString("state_hash", g.stateHash);
    // The build description is free-form (whatever machineDescription() wrote).
    if (auto build = root->optValue("build")) {
      if (!build->isObject()) build->fail("must be an object");
      else g.build = json::OrderedJson::parse(build->raw().dump());
    }
    readToleranceMap(*root, "tolerances", g.overrides, path.string());
    // Metrics: scalars only (the summary flattened), at least one.
    if (auto metrics = root->value("metrics")) {
      if (auto obj = metrics->asObject()) {
        if (metrics->raw().empty()) metrics->fail("has no metrics");
        for (auto it = metrics->raw().begin(); it != metrics->raw().end(); ++it) {
          auto v = obj->value(it.key());
          if (v && (v->raw().is_object() || v->raw().is_array())) v->fail("must be a number, string, boolean or null");
          g.metrics.emplace_back(it.key(), it.value());
        }
      }
    }
    // The file is named after its scenario, so a renamed copy cannot pass for another one.
    if (root->has("scenario") && !g.scenario.empty() && g.scenario != path.stem().string())
      root->fail("scenario", "is \"" + g.scenario + "\" but the file is named for \"" + path.stem().string() + "\"");
  }
  TAKO_TRY(reader.finish());
  return g;
}

std::string formatGolden(const Golden& golden) {
  json::OrderedJson out = json::OrderedJson::object();
  out["scenario"] = golden.scenario;
  out["source"] = golden.source;
  out["updated"] = golden.updated;
  out["state_hash"] = golden.stateHash;
  out["build"] = golden.build.is_object() ? golden.build : json::OrderedJson::object();
  json::OrderedJson tol = json::OrderedJson::object();
  for (const auto& [name, t] : golden.overrides) tol[name] = {{"abs", t.absolute}, {"rel", t.relative}, {"reason", t.reason}};
  out["tolerances"] = tol;
  json::OrderedJson metrics = json::OrderedJson::object();
  for (const auto& [name, v] : golden.metrics) metrics[name] = json::OrderedJson::parse(v.dump());
  out["metrics"] = metrics;
  return out.dump(2) + "\n";
}

FlatJson summaryMetrics(const json::Json& summary, const ToleranceTable& table) {
  FlatJson out;
  for (auto& [key, value] : flatten(summary))
    if (table.ignored.count(leafName(key)) == 0) out.emplace_back(key, value);
  return out;
}

const Tolerance& toleranceFor(const std::string& metric, const Golden& golden, const ToleranceTable& table) {
  if (auto it = golden.overrides.find(metric); it != golden.overrides.end()) return it->second;
  const std::string field = leafName(metric);
  if (auto it = golden.overrides.find(field); it != golden.overrides.end()) return it->second;
  if (auto it = table.byField.find(field); it != table.byField.end()) return it->second;
  return table.fallback;
}

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Pass: return "ok";
    case Verdict::Fail: return "REGRESSION";
    case Verdict::Missing: return "MISSING";
    case Verdict::New: return "new";
  }
  return "?";
}

std::vector<MetricRow> compare(const Golden& golden, const FlatJson& got, const ToleranceTable& table) {
  std::vector<MetricRow> rows;
  std::map<std::string, const json::Json*> gotByName;
  for (const auto& [k, v] : got) gotByName[k] = &v;
  std::map<std::string, bool> inGolden;
  for (const auto& [name, want] : golden.metrics) {
    inGolden[name] = true;
    MetricRow row;
    row.metric = name;
    row.golden = want;
    row.difference = std::nan("");
    auto it = gotByName.find(name);
    if (it == gotByName.end()) {
      row.verdict = Verdict::Missing;
      rows.push_back(std::move(row));
      continue;
    }
    row.got = *it->second;
    if (want.is_number() && row.got.is_number()) {
      // Absolute plus relative, as numpy's isclose: the absolute part covers values
      // near zero, the relative part large ones.
      const Tolerance& t = toleranceFor(name, golden, table);
      const double a = want.get<double>(), b = row.got.get<double>();
      row.difference = b - a;
      row.allowed = t.absolute + t.relative * std::abs(a);
      row.verdict = std::abs(row.difference) <= row.allowed ? Verdict::Pass : Verdict::Fail;
    } else {
      // Strings (status, kite state), booleans and nulls must match exactly.
      row.verdict = want == row.got ? Verdict::Pass : Verdict::Fail;
    }
    rows.push_back(std::move(row));
  }
  for (const auto& [name, v] : got) {
    if (inGolden.count(name)) continue;
    MetricRow row;
    row.metric = name;
    row.got = v;
    row.difference = std::nan("");
    row.verdict = Verdict::New;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string formatValue(const json::Json& value) {
  if (value.is_number_integer() || value.is_number_unsigned()) return value.dump();
  if (value.is_number()) {
    char s[32];
    std::snprintf(s, sizeof s, "%.6g", value.get<double>());
    return s;
  }
  if (value.is_string()) return value.get<std::string>();
  if (value.is_null()) return "null";
  return value.dump();
}

}  // namespace tako::regress
