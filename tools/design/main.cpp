// tako-design: how a kite design flies over a range of winds, and how one design
// parameter changes that (docs/design-tool.md is the manual).
//   tako-design KITE [--wind 2:15:1] [--vary FIELD=A:B:STEP] [--report DIR] [--json FILE]
//                    [--duration S] [--line M] [--min-elevation DEG] [-j N]
// Each (wind, value) pair is one headless flight in its own process, as in the
// steady-flight scenario: flat field, steady wind, a 30 m line held still at 1.5 m,
// released 10° off the wind so the lateral mode rings and can be measured.
// Exit codes: 0 done; 2 bad arguments or a kite that cannot be read or changed.

#include "Analysis.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/regress/Support.h"
#include "tako/sim/Runner.h"
#include "tako/sim/World.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace tako;
using namespace tako::regress;
using namespace tako::design;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTraceIntervalS = 0.05;   // 20 Hz: ten samples per cycle up to 2 Hz
constexpr double kOscillationFromS = 3.0;  // after the release transient
// Noise floors of the fit: 1 mm of lateral wander, 0.01° of elevation.
constexpr double kLateralNoiseM = 1e-3;
constexpr double kElevationNoiseDeg = 1e-2;

int usage(const std::string& message) {
  if (!message.empty()) std::fprintf(stderr, "tako design: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: tako design KITE [--wind A:B:STEP] [--vary FIELD=A:B:STEP] [--report DIR] [--json FILE]\n"
               "                        [--duration S] [--line M] [--min-elevation DEG] [-j N]\n  FIELD:");
  for (const DesignField& f : designFields()) std::fprintf(stderr, " %s", f.name);
  std::fprintf(stderr, "\n");
  return 2;
}

struct Setup {
  std::string kite;
  double durationS = 60.0;
  double lineM = 30.0;
};

// The flight every design run makes: steady-flight's setup with the wind and the kite
// given (content/scenarios/steady-flight.json).
sim::ScenarioDef designScenario(const Setup& setup, double windMps) {
  sim::ScenarioDef s;
  s.name = "design-" + setup.kite;
  s.durationS = setup.durationS;
  s.seed = 11;
  s.sourceFile = "<tako design>";
  s.environment.name = "flat-field";
  s.environment.sourceFile = s.sourceFile;
  s.environment.fieldPath = "environment";
  s.wind.speedMps = windMps;
  s.wind.directionDeg = 0.0;
  s.wind.gustAmplitude = 0.0;
  sim::KiteSlotDef slot;
  slot.kite.name = setup.kite;
  slot.kite.sourceFile = s.sourceFile;
  slot.kite.fieldPath = "kites[0].kite";
  slot.lineLengthM = setup.lineM;
  slot.handM = Vec3(0.0, 1.5, 0.0);
  slot.launch.elevationDeg = 40.0;
  slot.launch.azimuthDeg = 10.0;
  slot.launch.angleOfAttackDeg = 25.0;
  s.kites.push_back(slot);
  return s;
}

Result<sim::WorldDef> designWorld(const Setup& setup, double windMps, const std::string& field, std::optional<double> value) {
  auto def = assets::resolveScenario(designScenario(setup, windMps));
  if (!def.ok()) return def.error();
  if (value) TAKO_TRY(applyField(def->kites[0], field, *value));
  return def;
}

int worker(const Setup& setup, double windMps, const std::string& field, std::optional<double> value, const std::string& tracePath) {
  auto def = designWorld(setup, windMps, field, value);
  if (!def.ok()) {
    std::fprintf(stderr, "%s\n", def.error().describe().c_str());
    return 2;
  }
  auto world = sim::World::create(*def);
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", world.error().describe().c_str());
    return 2;
  }
  std::ofstream trace(tracePath, std::ios::trunc);
  sim::RunOptions options;
  options.trace = &trace;
  options.traceIntervalS = kTraceIntervalS;
  std::cout << sim::run(**world, options).toJson().dump(2) << '\n';
  return 0;
}

struct Point {
  std::optional<double> value;  // the varied field's value (none without --vary)
  double windMps = 0.0;
  int exitCode = -1;
  std::string error;
  json::Json summary;
  Trace trace;
  Flyability fly;
  double elevationDeg = kNaN, tensionN = kNaN, alphaDeg = kNaN, lateralStdM = kNaN;
  Oscillation lateral, pitch;
};

double num(const json::Json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", decimals, v);
  return s;
}
std::string fmt(const std::optional<double>& v, int decimals) { return v ? fmt(*v, decimals) : "-"; }

json::OrderedJson optJson(const std::optional<double>& v) { return v ? json::OrderedJson(*v) : json::OrderedJson(nullptr); }
json::OrderedJson numJson(double v) { return std::isfinite(v) ? json::OrderedJson(v) : json::OrderedJson(nullptr); }

json::OrderedJson oscillationJson(const Oscillation& o) {
  return {{"frequency_hz", optJson(o.frequencyHz)}, {"damping_ratio", optJson(o.dampingRatio)}, {"peaks", o.peaks},
          {"first_amplitude", o.firstAmplitude}};
}

}  // namespace

int main(int argc, char** argv) {
  Setup setup;
  std::string windText = "2:15:1", varyText, reportDir, jsonPath, tracePath;
  double minElevationDeg = 20.0;
  int jobs = 0;
  bool workerMode = false;
  std::optional<double> workerValue;
  std::string workerField;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::optional<std::string> { return i + 1 < argc ? std::optional<std::string>(argv[++i]) : std::nullopt; };
    auto number = [](const std::string& t, double& out) {
      char* end = nullptr;
      out = std::strtod(t.c_str(), &end);
      return !t.empty() && *end == '\0' && std::isfinite(out);
    };
    std::optional<std::string> v;
    if (a == "--wind") { if (!(v = next())) return usage("--wind expects A:B:STEP"); windText = *v; }
    else if (a == "--vary") { if (!(v = next())) return usage("--vary expects FIELD=A:B:STEP"); varyText = *v; }
    else if (a == "--report") { if (!(v = next())) return usage("--report expects a folder"); reportDir = *v; }
    else if (a == "--json") { if (!(v = next())) return usage("--json expects a file"); jsonPath = *v; }
    else if (a == "--duration") { if (!(v = next()) || !number(*v, setup.durationS) || setup.durationS < 10.0 || setup.durationS > 600.0) return usage("--duration expects seconds in [10, 600]"); }
    else if (a == "--line") { if (!(v = next()) || !number(*v, setup.lineM) || setup.lineM < 1.0 || setup.lineM > 1000.0) return usage("--line expects metres in [1, 1000]"); }
    else if (a == "--min-elevation") { if (!(v = next()) || !number(*v, minElevationDeg) || minElevationDeg < 0.0 || minElevationDeg > 90.0) return usage("--min-elevation expects degrees in [0, 90]"); }
    else if (a == "-j" || a == "--jobs") {
      double n = 0;
      if (!(v = next()) || !number(*v, n) || n < 1 || n != std::floor(n)) return usage("-j expects a whole number ≥ 1");
      jobs = static_cast<int>(n);
    }
    else if (a == "--worker") workerMode = true;
    else if (a == "--trace") { if (!(v = next())) return usage("--trace expects a file"); tracePath = *v; }
    else if (a == "--set") {
      double x = 0;
      if (!(v = next()) || v->find('=') == std::string::npos || !number(v->substr(v->find('=') + 1), x)) return usage("--set expects FIELD=VALUE");
      workerField = v->substr(0, v->find('='));
      workerValue = x;
    }
    else if (a == "-h" || a == "--help") { usage(""); return 0; }
    else if (!a.empty() && a[0] == '-') return usage("unknown option " + a);
    else if (setup.kite.empty()) setup.kite = a;
    else return usage("expected one kite, got '" + a + "' as well");
  }
  if (setup.kite.empty()) return usage("expected a kite name (a file under content/kites/)");

  auto winds = parseRange(windText, "--wind", 100);
  if (!winds.ok()) return usage(winds.error().describe());
  for (double w : *winds)
    if (w < 0.0 || w > 60.0) return usage("--wind: " + fmt(w, 2) + " m/s is outside [0, 60]");

  if (workerMode) {
    if (tracePath.empty() || winds->size() != 1) return usage("--worker needs one --wind and --trace");
    return worker(setup, winds->front(), workerField, workerValue, tracePath);
  }

  // The sweep: FIELD=A:B:STEP, checked on the kite before anything runs.
  std::string field;
  std::vector<std::optional<double>> values = {std::nullopt};
  if (!varyText.empty()) {
    const auto eq = varyText.find('=');
    if (eq == std::string::npos) return usage("--vary expects FIELD=A:B:STEP, got \"" + varyText + "\"");
    field = varyText.substr(0, eq);
    auto range = parseRange(varyText.substr(eq + 1), "--vary " + field, 50);
    if (!range.ok()) return usage(range.error().describe());
    values.clear();
    for (double x : *range) values.emplace_back(x);
  }
  auto kite = assets::loadKite(setup.kite);
  if (!kite.ok()) {
    std::fprintf(stderr, "tako design: %s\n", kite.error().describe().c_str());
    return 2;
  }
  double baseline = kNaN;
  if (!field.empty()) {
    auto base = fieldValue(*kite, field);
    if (!base.ok()) return usage(base.error().describe());
    baseline = *base;
    for (const auto& x : values) {
      aero::KiteDef copy = *kite;
      if (Status s = applyField(copy, field, *x); !s.ok()) return usage(s.error().describe());
    }
  }

  std::string pattern = (fs::temp_directory_path() / "tako-design-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) return usage("cannot create a work folder");
  const fs::path work(pattern);
  std::vector<Point> points;
  std::vector<Job> jobList;
  for (const auto& x : values)
    for (double w : *winds) {
      Point p;
      p.value = x;
      p.windMps = w;
      const std::string stem = "run" + std::to_string(points.size());
      Job j;
      j.argv = {selfExecutable().string(), setup.kite, "--worker", "--wind", fmt(w, 6), "--trace", (work / (stem + ".csv")).string(),
                "--duration", fmt(setup.durationS, 6), "--line", fmt(setup.lineM, 6)};
      if (x) {
        char s[64];
        std::snprintf(s, sizeof s, "%s=%.17g", field.c_str(), *x);
        j.argv.insert(j.argv.end(), {"--set", s});
      }
      j.stdoutPath = work / (stem + ".json");
      j.stderrPath = work / (stem + ".err");
      j.label = (x ? field + "=" + fmt(*x, 3) + " " : std::string()) + fmt(w, 1) + " m/s";
      jobList.push_back(std::move(j));
      points.push_back(std::move(p));
    }

  Progress progress("design", jobList.size());
  runJobs(jobList, jobs > 0 ? jobs : localCores(), [&](std::size_t i, const JobResult& r) {
    points[i].exitCode = r.exitCode;
    if (!r.startError.empty()) points[i].error = r.startError;
    progress.step(jobList[i].label + " (" + fmt(r.wallTimeS, 1) + " s)");
  });
  progress.finish();

  // Read each flight: its summary for the steady values, its series for the oscillations.
  for (std::size_t i = 0; i < points.size(); ++i) {
    Point& p = points[i];
    const std::string stem = "run" + std::to_string(i);
    if (p.exitCode != 0 && p.error.empty()) {
      auto err = readFile(work / (stem + ".err"));
      p.error = "exit " + std::to_string(p.exitCode) + ": " + (err.ok() ? *err : "");
    }
    if (p.error.empty()) {
      auto doc = json::parseFile(work / (stem + ".json"));
      auto trace = readTrace(work / (stem + ".csv"));
      if (!doc.ok()) p.error = doc.error().describe();
      else if (!trace.ok()) p.error = trace.error().describe();
      else { p.summary = *doc; p.trace = std::move(*trace); }
    }
    if (!p.error.empty()) {
      p.fly = {false, p.error};
      continue;
    }
    const json::Json& k = p.summary["kites"][0];
    p.elevationDeg = num(k, "elevation_mean_deg");
    p.tensionN = num(k, "tension_mean_N");
    p.alphaDeg = num(k, "alpha_mean_deg");
    p.lateralStdM = num(k, "lateral_std_m");
    p.fly = judgeFlight(p.summary.value("status", "?"), k.value("state", "?"), !k["grounded_at_s"].is_null(), p.elevationDeg, minElevationDeg);
    std::vector<double> t, y;
    p.trace.series(0, "lateral_m", t, y);
    p.lateral = analyseOscillation(t, y, kOscillationFromS, kLateralNoiseM);
    p.trace.series(0, "elevation_deg", t, y);
    p.pitch = analyseOscillation(t, y, kOscillationFromS, kElevationNoiseDeg);
  }

  // The table, one row per flight, then the flyable range per value.
  const bool varied = !field.empty();
  if (varied) std::printf("%14s ", field.c_str());
  std::printf("%8s %6s %9s %9s %8s %10s %10s %9s %10s %9s  %s\n", "wind", "flies",
              "elev_deg", "tension_N", "alpha", "lat_std_m", "lat_hz", "lat_zeta", "pitch_hz", "pitch_zeta", "note");
  for (const Point& p : points) {
    if (varied) std::printf("%14s ", fmt(*p.value, 4).c_str());
    std::printf("%8s %6s %9s %9s %8s %10s %10s %9s %10s %9s  %s\n", fmt(p.windMps, 2).c_str(), p.fly.flies ? "yes" : "no",
                fmt(p.elevationDeg, 2).c_str(), fmt(p.tensionN, 2).c_str(), fmt(p.alphaDeg, 2).c_str(), fmt(p.lateralStdM, 4).c_str(),
                fmt(p.lateral.frequencyHz, 3).c_str(), fmt(p.lateral.dampingRatio, 3).c_str(), fmt(p.pitch.frequencyHz, 3).c_str(),
                fmt(p.pitch.dampingRatio, 3).c_str(), p.fly.reason.c_str());
  }
  json::OrderedJson flyable = json::OrderedJson::array();
  for (const auto& x : values) {
    std::optional<double> lo, hi;
    for (const Point& p : points)
      if (p.value == x && p.fly.flies) {
        lo = lo ? std::min(*lo, p.windMps) : p.windMps;
        hi = hi ? std::max(*hi, p.windMps) : p.windMps;
      }
    // A bound at the edge of the sweep is only a bound of the sweep.
    const std::string loText = !lo ? "-" : (*lo == winds->front() && winds->size() > 1 ? "≤ " : "") + fmt(*lo, 2);
    const std::string hiText = !hi ? "-" : (*hi == winds->back() && winds->size() > 1 ? "≥ " : "") + fmt(*hi, 2);
    std::printf("%sflies from %s to %s m/s\n", x ? (field + " = " + fmt(*x, 4) + ": ").c_str() : "", loText.c_str(), hiText.c_str());
    flyable.push_back({{"value", optJson(x)}, {"min_wind_mps", optJson(lo)}, {"max_wind_mps", optJson(hi)},
                       {"min_at_sweep_edge", lo && *lo == winds->front()}, {"max_at_sweep_edge", hi && *hi == winds->back()}});
  }

  if (!jsonPath.empty()) {
    json::OrderedJson out = json::OrderedJson::object();
    out["kite"] = setup.kite;
    out["field"] = field.empty() ? json::OrderedJson(nullptr) : json::OrderedJson(field);
    out["baseline"] = numJson(baseline);
    out["duration_s"] = setup.durationS;
    out["line_length_m"] = setup.lineM;
    json::OrderedJson runs = json::OrderedJson::array();
    for (const Point& p : points)
      runs.push_back({{"value", optJson(p.value)}, {"wind_mps", p.windMps}, {"flies", p.fly.flies}, {"reason", p.fly.reason},
                      {"elevation_deg", numJson(p.elevationDeg)}, {"tension_N", numJson(p.tensionN)},
                      {"alpha_deg", numJson(p.alphaDeg)}, {"lateral_std_m", numJson(p.lateralStdM)},
                      {"lateral", oscillationJson(p.lateral)}, {"pitch", oscillationJson(p.pitch)}});
    out["runs"] = std::move(runs);
    out["flyable"] = flyable;
    if (Status s = writeFileAtomically(jsonPath, out.dump(2) + "\n"); !s.ok()) {
      std::fprintf(stderr, "tako design: %s\n", s.error().describe().c_str());
      return 2;
    }
  }

  if (!reportDir.empty()) {
    std::error_code ec;
    fs::create_directories(reportDir, ec);
    static const std::uint32_t kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0x9467bd, 0xff7f0e, 0x8c564b, 0xe377c2, 0x7f7f7f};
    std::ostringstream md;
    md << "# Design report: " << setup.kite << "\n\n" << utcNow() << ". Flat field, steady wind, " << setup.lineM << " m line, "
       << setup.durationS << " s per flight (steady values over the second half).";
    if (varied) md << " Varying `" << field << "` (the kite's own value: " << fmt(baseline, 4) << ").";
    md << "\n\n";
    // Steady values against the wind, one line per value of the varied field.
    const std::vector<std::tuple<std::string, std::string, double Point::*>> quantities = {
        {"elevation", "elevation (deg)", &Point::elevationDeg}, {"tension", "tension (N)", &Point::tensionN},
        {"alpha", "angle of attack (deg)", &Point::alphaDeg}, {"lateral", "lateral wander, std (m)", &Point::lateralStdM}};
    for (const auto& [file, label, member] : quantities) {
      Plot plot;
      plot.markers = true;
      plot.xLabel = varied && winds->size() == 1 ? field : "wind (m/s)";
      plot.yLabel = label;
      plot.title = setup.kite + ": " + label + (varied && winds->size() == 1 ? " against " + field + " at " + fmt(winds->front(), 1) + " m/s" : " against the wind");
      if (varied && winds->size() == 1) {
        PlotSeries s;
        for (const Point& p : points) { s.xs.push_back(*p.value); s.ys.push_back(p.fly.flies ? p.*member : kNaN); }
        plot.series.push_back(s);
      } else {
        for (std::size_t vi = 0; vi < values.size(); ++vi) {
          PlotSeries s;
          s.rgb = kColours[vi % 8];
          s.label = values[vi] ? field + " = " + fmt(*values[vi], 3) : "";
          for (const Point& p : points)
            if (p.value == values[vi]) { s.xs.push_back(p.windMps); s.ys.push_back(p.fly.flies ? p.*member : kNaN); }
          plot.series.push_back(s);
        }
      }
      const std::string png = setup.kite + "-" + file + ".png";
      if (Status st = writePlotPng(plot, fs::path(reportDir) / png); !st.ok()) {
        std::fprintf(stderr, "tako design: %s\n", st.error().describe().c_str());
        return 2;
      }
      md << "![" << file << "](" << png << ")\n";
    }
    // The lateral series of every flight at the first wind: the oscillation the fit reads.
    {
      Plot plot;
      plot.title = setup.kite + ": lateral offset after release at " + fmt(winds->front(), 1) + " m/s";
      plot.xLabel = "time (s)";
      plot.yLabel = "lateral (m)";
      std::size_t vi = 0;
      for (const Point& p : points) {
        if (p.windMps != winds->front() || !p.error.empty()) continue;
        PlotSeries s;
        p.trace.series(0, "lateral_m", s.xs, s.ys);
        s.rgb = kColours[vi++ % 8];
        s.label = p.value ? field + " = " + fmt(*p.value, 3) : "";
        plot.series.push_back(std::move(s));
      }
      const std::string png = setup.kite + "-lateral-series.png";
      if (Status st = writePlotPng(plot, fs::path(reportDir) / png); !st.ok()) {
        std::fprintf(stderr, "tako design: %s\n", st.error().describe().c_str());
        return 2;
      }
      md << "![lateral series](" << png << ")\n\n";
    }
    md << "| " << (varied ? field + " | " : "") << "wind (m/s) | flies | elevation (deg) | tension (N) | α (deg) | lateral std (m) | "
       << "lateral f (Hz) | lateral ζ | pitch f (Hz) | pitch ζ | note |\n|" << (varied ? "---|" : "") << "---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Point& p : points)
      md << "| " << (varied ? fmt(*p.value, 4) + " | " : "") << fmt(p.windMps, 2) << " | " << (p.fly.flies ? "yes" : "no") << " | "
         << fmt(p.elevationDeg, 2) << " | " << fmt(p.tensionN, 2) << " | " << fmt(p.alphaDeg, 2) << " | " << fmt(p.lateralStdM, 4)
         << " | " << fmt(p.lateral.frequencyHz, 3) << " | " << fmt(p.lateral.dampingRatio, 3) << " | " << fmt(p.pitch.frequencyHz, 3)
         << " | " << fmt(p.pitch.dampingRatio, 3) << " | " << p.fly.reason << " |\n";
    md << "\nFlyable range:\n\n";
    for (const auto& f : flyable)
      md << "- " << (f["value"].is_null() ? "" : field + " = " + fmt(f["value"].get<double>(), 4) + ": ")
         << (f["min_wind_mps"].is_null() ? "does not fly in this sweep" : "from " + fmt(f["min_wind_mps"].get<double>(), 2) + " to " + fmt(f["max_wind_mps"].get<double>(), 2) + " m/s")
         << "\n";
    if (Status st = writeFileAtomically(fs::path(reportDir) / "design.md", md.str()); !st.ok()) {
      std::fprintf(stderr, "tako design: %s\n", st.error().describe().c_str());
      return 2;
    }
    std::printf("report: %s\n", (fs::path(reportDir) / "design.md").c_str());
  }
  std::error_code ec;
  fs::remove_all(work, ec);
  for (const Point& p : points)
    if (!p.error.empty() && p.exitCode == 2) {
      std::fprintf(stderr, "tako design: %s\n", p.error.c_str());
      return 2;
    }
  return 0;
}
