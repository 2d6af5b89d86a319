#include "tako/sim/Runner.h"

#include "tako/core/StateHash.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace tako::sim {
namespace {

json::OrderedJson vec3Json(const Vec3& v) { return json::OrderedJson::array({v.x(), v.y(), v.z()}); }

// JSON cannot carry NaN: a non-finite value is written as null (the status says why).
json::OrderedJson number(double x) { return std::isfinite(x) ? json::OrderedJson(x) : json::OrderedJson(nullptr); }

}  // namespace

void writeTraceRows(std::ostream& out, const World& world) {
  char line[512];
  for (std::size_t i = 0; i < world.kiteCount(); ++i) {
    const KiteSample& s = world.kiteSample(i);
    std::snprintf(line, sizeof line, "%.6f,%zu,%s,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.8f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%s\n",
                  world.timeS(), i, world.kiteName(i).c_str(), s.kitePositionM.x(), s.kitePositionM.y(),
                  s.kitePositionM.z(), s.kitePositionM.y(), elevationDeg(s), s.tensionAtHandN, s.tensionAtKiteN,
                  lateralOffsetM(s, world.meanWindDirection()), s.maxStrain, s.angleOfAttackDeg, s.lineOutM,
                  s.handPositionM.x(), s.handPositionM.y(), s.handPositionM.z(), s.windAtKiteMps.norm(),
                  kiteStateName(s.state));
    out << line;
  }
}


std::string traceHeader() {
  return "t_s,kite_index,kite,x_m,y_m,z_m,altitude_m,elevation_deg,tension_hand_N,tension_kite_N,lateral_m,"
         "max_strain,alpha_deg,line_out_m,hand_x_m,hand_y_m,hand_z_m,wind_at_kite_mps,state\n";
}

RunSummary run(World& world, const RunOptions& options) {
  const ScenarioDef& scenario = world.scenario();
  const auto totalSteps = static_cast<std::uint64_t>(std::llround(scenario.durationS / scenario.dtS));
  std::vector<KiteRecorder> recorders;
  for (std::size_t i = 0; i < world.kiteCount(); ++i)
    recorders.emplace_back(world.kiteName(i), 0.5 * scenario.durationS, world.meanWindDirection());

  std::uint64_t traceEvery = 0;
  if (options.trace != nullptr && options.traceIntervalS > 0.0) {
    traceEvery = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(options.traceIntervalS / scenario.dtS)));
    *options.trace << traceHeader();
    writeTraceRows(*options.trace, world);
  }

  const auto start = std::chrono::steady_clock::now();
  while (world.steps() < totalSteps) {
    if (world.step() != RunStatus::Ok) break;
    for (std::size_t i = 0; i < recorders.size(); ++i) recorders[i].add(world.kiteSample(i));
    if (traceEvery != 0 && world.steps() % traceEvery == 0) writeTraceRows(*options.trace, world);
  }
  const auto end = std::chrono::steady_clock::now();

  RunSummary summary;
  summary.scenario = scenario.name;
  summary.status = world.status();
  summary.message = world.statusMessage();
  summary.simTimeS = world.timeS();
  summary.wallTimeS = std::chrono::duration<double>(end - start).count();
  summary.steps = world.steps();
  summary.stateHash = world.stateHash();
  for (const KiteRecorder& r : recorders) summary.kites.push_back(r.summary());
  return summary;
}

json::OrderedJson RunSummary::toJson() const {
  json::OrderedJson out = json::OrderedJson::object();
  out["scenario"] = scenario;
  out["status"] = runStatusName(status);
  if (!message.empty()) out["message"] = message;
  out["sim_time_s"] = number(simTimeS);
  out["wall_time_s"] = number(wallTimeS);
  out["real_time_factor"] = number(realTimeFactor());
  out["steps"] = steps;
  out["state_hash"] = StateHash::toHex(stateHash);
  json::OrderedJson list = json::OrderedJson::array();
  for (const KiteSummary& k : kites) {
    json::OrderedJson j = json::OrderedJson::object();
    j["kite"] = k.kite;
    j["state"] = kiteStateName(k.state);
    j["final_position_m"] = vec3Json(k.finalPositionM);
    j["altitude_mean_m"] = number(k.altitudeMeanM);
    j["altitude_std_m"] = number(k.altitudeStdM);
    j["elevation_mean_deg"] = number(k.elevationMeanDeg);
    j["elevation_std_deg"] = number(k.elevationStdDeg);
    j["tension_mean_N"] = number(k.tensionMeanN);
    j["tension_std_N"] = number(k.tensionStdN);
    j["tension_max_N"] = number(k.tensionMaxN);
    j["max_strain"] = number(k.maxStrain);
    j["lateral_mean_m"] = number(k.lateralMeanM);
    j["lateral_std_m"] = number(k.lateralStdM);
    j["alpha_mean_deg"] = number(k.angleOfAttackMeanDeg);
    j["alpha_std_deg"] = number(k.angleOfAttackStdDeg);
    j["line_out_m"] = number(k.lineOutM);
    j["grounded_at_s"] = k.groundedAtS >= 0.0 ? json::OrderedJson(k.groundedAtS) : json::OrderedJson(nullptr);
    list.push_back(std::move(j));
  }
  out["kites"] = std::move(list);
  return out;
}

}  // namespace tako::sim
