#include "tako/sim/Match.h"

#include "tako/core/StateHash.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace tako::sim {
namespace {

using json::Object;
using json::Range;
using json::Value;

// The fields a match has beyond a scenario's, at the top and in each kite.
constexpr const char* kMatchOnlyTop[] = {"time_limit_s", "rules"};
constexpr const char* kMatchOnlyKite[] = {"name", "line", "pilot"};

json::OrderedJson number(double x) { return std::isfinite(x) ? json::OrderedJson(x) : json::OrderedJson(nullptr); }

}  // namespace

const char* lineTypeName(LineType type) { return type == LineType::Bidoro ? "bidoro" : "cotton"; }

LineWearDef lineMaterial(LineType type) {
  // Cotton abrades little; glass powder glued on (bidoro, the fighting line) ten times
  // as much, and the coating makes the line tougher too. Sawn at 2 N and 1.5 m/s, bidoro
  // parts cotton in under 3 s, bidoro in 5 s; cotton on cotton takes half a minute
  // (docs/kenka.md).
  if (type == LineType::Bidoro) return LineWearDef{1.0, 15.0};
  return LineWearDef{0.1, 8.0};
}

const char* matchEventName(MatchEvent::Type type) {
  switch (type) {
    case MatchEvent::Type::Cut: return "cut";
    case MatchEvent::Type::Grounded: return "grounded";
    case MatchEvent::Type::Winner: return "winner";
    case MatchEvent::Type::TimeUp: return "time_up";
  }
  return "?";
}

const char* matchKiteStateName(MatchKiteStatus::State state) {
  switch (state) {
    case MatchKiteStatus::State::Flying: return "flying";
    case MatchKiteStatus::State::Cut: return "cut";
    case MatchKiteStatus::State::Grounded: return "grounded";
  }
  return "?";
}

bool isMatchDocument(const json::Json& document) { return document.is_object() && document.contains("time_limit_s"); }

Result<MatchDef> parseMatch(const json::Json& document, const std::string& file) {
  // The scenario part is read by the scenario parser from a copy without the match's
  // own fields (time_limit_s becomes duration_s); those are read here.
  json::Json scenario = document;
  if (scenario.is_object()) {
    if (scenario.contains("duration_s"))
      return makeError(file, "duration_s", "a match has time_limit_s instead of duration_s");
    if (scenario.contains("time_limit_s")) scenario["duration_s"] = scenario["time_limit_s"];
    for (const char* key : kMatchOnlyTop) scenario.erase(key);
    if (scenario.contains("kites") && scenario["kites"].is_array())
      for (auto& kite : scenario["kites"])
        if (kite.is_object())
          for (const char* key : kMatchOnlyKite) kite.erase(key);
  }
  MatchDef def;
  json::Reader reader(document, file);
  if (auto o = reader.root()) {
    double limitS = 0.0;
    // A match is short: a minute or a few; an hour is the most anyone flies one.
    o->number("time_limit_s", limitS, Range{0.0, 3600.0, true, false});
    if (auto r = o->optObject("rules")) {
      r->optBoolean("ground_is_out", def.rules.groundIsOut);
      r->optNumber("grace_s", def.rules.graceS, Range::between(0.0, 600.0));
      r->optNumber("points_per_cut", def.rules.pointsPerCut, Range::between(0.0, 1e6));
      r->optNumber("points_per_s", def.rules.pointsPerS, Range::between(0.0, 1e6));
    }
    // Everything else is the scenario's; mark it known here, it is checked below.
    for (const auto& [key, value] : document.items()) {
      (void)value;
      o->has(key);
    }
    o->array(
        "kites",
        [&](const Value& v, std::size_t i) {
          MatchKiteDef& k = def.kites.emplace_back();
          k.name = "kite " + std::to_string(i + 1);
          auto ko = v.asObject();
          if (!ko) return;
          ko->optString("name", k.name);
          ko->enumeration("line", k.line, {{"cotton", LineType::Cotton}, {"bidoro", LineType::Bidoro}}, false);
          if (auto p = ko->optObject("pilot")) {
            p->enumeration("type", k.pilot.kind, {{"player", PilotDef::Kind::Player}, {"ai", PilotDef::Kind::Ai}});
            p->optNumber("difficulty", k.pilot.difficulty, Range::between(0.0, 1.0));
          }
          for (const auto& [key, value] : v.raw().items()) {
            (void)value;
            ko->has(key);
          }
        },
        // 2 to 6 kites: a duel to a melee; more would not fit in one view.
        2, false);
    if (def.kites.size() > 6) o->fail("kites", "expected 2 to 6 kites, got " + std::to_string(def.kites.size()));
  }
  TAKO_TRY(reader.finish());
  auto parsed = parseScenario(scenario, file);
  if (!parsed.ok()) return parsed.error();
  def.scenario = std::move(*parsed);
  return def;
}

Match::Match(const MatchDef& def, std::unique_ptr<World> world) : m_def(def), m_world(std::move(world)) {}

Result<std::unique_ptr<Match>> Match::create(const MatchDef& def, WorldDef world) {
  if (def.kites.size() != def.scenario.kites.size() || world.scenario.kites.size() != def.kites.size())
    return makeError(def.scenario.sourceFile, "kites", "internal: the match's kites do not match its scenario");
  world.lineWear.clear();
  for (const MatchKiteDef& k : def.kites) world.lineWear.push_back(lineMaterial(k.line));
  world.stringContact = true;
  auto built = World::create(world);
  if (!built.ok()) return built.error();
  std::unique_ptr<Match> match(new Match(def, std::move(*built)));
  // Each AI pilot its own random stream from the match's seed, so adding a player does
  // not change the others' choices.
  const Rng root(def.scenario.seed);
  for (std::size_t i = 0; i < def.kites.size(); ++i) {
    if (def.kites[i].pilot.kind == PilotDef::Kind::Ai)
      match->m_pilots.push_back(
          std::make_unique<AiPilot>(i, def.kites[i].pilot.difficulty, root.fork(100 + i), *match->m_world));
    else
      match->m_pilots.push_back(nullptr);
  }
  std::vector<double> skills;
  for (const MatchKiteDef& k : def.kites) skills.push_back(k.pilot.kind == PilotDef::Kind::Ai ? k.pilot.difficulty : 0.5);
  for (auto& pilot : match->m_pilots)
    if (pilot) pilot->setOpponentDifficulties(skills);
  match->m_status.resize(def.kites.size());
  return match;
}

void Match::setPlayerInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps) {
  if (kite >= m_pilots.size() || m_pilots[kite]) return;
  m_world->setHandInput(kite, handFromFlyerM, reelRateMps);
}

RunStatus Match::step() {
  if (m_finished || m_world->status() != RunStatus::Ok) return m_world->status();
  std::vector<bool> flying(m_status.size());
  for (std::size_t i = 0; i < m_status.size(); ++i) flying[i] = m_status[i].state == MatchKiteStatus::State::Flying;
  const double dtS = m_world->scenario().dtS;
  for (std::size_t i = 0; i < m_pilots.size(); ++i) {
    if (!m_pilots[i]) continue;
    const HandCommand c = m_pilots[i]->update(*m_world, flying, dtS);
    m_world->setHandInput(i, c.handFromFlyerM, c.reelRateMps);
  }
  const RunStatus status = m_world->step();
  if (status != RunStatus::Ok) return status;
  applyRules();
  return status;
}

void Match::applyRules() {
  const double t = m_world->timeS();
  const MatchRulesDef& rules = m_def.rules;
  // Outs, in kite order: a cut string, then the ground.
  for (std::size_t i = 0; i < m_status.size(); ++i) {
    MatchKiteStatus& s = m_status[i];
    const KiteCombat c = m_world->combat(i);
    s.lineWearFraction = c.lineWearFraction;
    s.tensionAtHandN = m_world->kiteSample(i).tensionAtHandN;
    s.inContact = c.contacts > 0;
    if (s.state != MatchKiteStatus::State::Flying) continue;
    s.flownS = t;
    if (c.cut) {
      s.state = MatchKiteStatus::State::Cut;
      s.outAtS = t;
      m_events.push_back({t, MatchEvent::Type::Cut, static_cast<int>(i), c.cutBy});
      if (c.cutBy >= 0 && static_cast<std::size_t>(c.cutBy) < m_status.size() && static_cast<std::size_t>(c.cutBy) != i)
        ++m_status[static_cast<std::size_t>(c.cutBy)].cuts;
    } else if (rules.groundIsOut && t >= rules.graceS && c.inGroundContact) {
      s.state = MatchKiteStatus::State::Grounded;
      s.outAtS = t;
      m_events.push_back({t, MatchEvent::Type::Grounded, static_cast<int>(i), -1});
    }
  }
  int flyingCount = 0, last = -1;
  for (std::size_t i = 0; i < m_status.size(); ++i) {
    MatchKiteStatus& s = m_status[i];
    s.score = rules.pointsPerCut * s.cuts + rules.pointsPerS * s.flownS;
    if (s.state == MatchKiteStatus::State::Flying) {
      ++flyingCount;
      last = static_cast<int>(i);
    }
  }
  // The last kite flying wins (none left: a draw).
  if (flyingCount <= 1) {
    finish(flyingCount == 1 ? last : -1);
    return;
  }
  // Time up: of the kites still flying, the one with the most cuts; a tie is a draw.
  const auto limitSteps = static_cast<std::uint64_t>(std::llround(m_def.scenario.durationS / m_def.scenario.dtS));
  if (m_world->steps() >= limitSteps) {
    m_events.push_back({t, MatchEvent::Type::TimeUp, -1, -1});
    int best = -1, bestCuts = -1;
    bool tie = false;
    for (std::size_t i = 0; i < m_status.size(); ++i) {
      if (m_status[i].state != MatchKiteStatus::State::Flying) continue;
      if (m_status[i].cuts > bestCuts) {
        bestCuts = m_status[i].cuts;
        best = static_cast<int>(i);
        tie = false;
      } else if (m_status[i].cuts == bestCuts) {
        tie = true;
      }
    }
    finish(tie ? -1 : best);
  }
}

void Match::finish(int winner) {
  m_finished = true;
  m_winner = winner;
  if (winner >= 0) m_events.push_back({m_world->timeS(), MatchEvent::Type::Winner, winner, -1});
}

MatchSummary runMatch(Match& match, const RunOptions& options) {
  World& world = match.world();
  const ScenarioDef& scenario = world.scenario();
  std::vector<KiteRecorder> recorders;
  for (std::size_t i = 0; i < world.kiteCount(); ++i)
    recorders.emplace_back(world.kiteName(i), 0.5 * scenario.durationS, world.meanWindDirection());
  std::uint64_t traceEvery = 0;
  if (options.trace != nullptr && options.traceIntervalS > 0.0) {
    traceEvery = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(options.traceIntervalS / scenario.dtS)));
    *options.trace << traceHeader();
  }
  const auto start = std::chrono::steady_clock::now();
  while (!match.finished()) {
    if (match.step() != RunStatus::Ok) break;
    for (std::size_t i = 0; i < recorders.size(); ++i) recorders[i].add(world.kiteSample(i));
    if (traceEvery != 0 && world.steps() % traceEvery == 0) writeTraceRows(*options.trace, world);
  }
  const auto end = std::chrono::steady_clock::now();
  MatchSummary out;
  RunSummary& run = out.run;
  run.scenario = scenario.name;
  run.status = world.status();
  run.message = world.statusMessage();
  run.simTimeS = world.timeS();
  run.wallTimeS = std::chrono::duration<double>(end - start).count();
  run.steps = world.steps();
  run.stateHash = world.stateHash();
  for (const KiteRecorder& r : recorders) run.kites.push_back(r.summary());
  out.events.assign(match.events().begin(), match.events().end());
  out.winner = match.winner();
  for (std::size_t i = 0; i < match.kiteCount(); ++i) {
    out.names.push_back(match.def().kites[i].name);
    out.kites.push_back(match.kiteStatus(i));
  }
  return out;
}

json::OrderedJson MatchSummary::toJson() const {
  json::OrderedJson out = run.toJson();
  json::OrderedJson list = json::OrderedJson::array();
  for (const MatchEvent& e : events) {
    json::OrderedJson j = json::OrderedJson::object();
    j["t"] = number(e.timeS);
    j["type"] = matchEventName(e.type);
    j["kite"] = e.kite >= 0 ? json::OrderedJson(e.kite) : json::OrderedJson(nullptr);
    if (e.kite >= 0 && static_cast<std::size_t>(e.kite) < names.size()) j["name"] = names[static_cast<std::size_t>(e.kite)];
    if (e.type == MatchEvent::Type::Cut) j["by"] = e.by >= 0 ? json::OrderedJson(e.by) : json::OrderedJson(nullptr);
    list.push_back(std::move(j));
  }
  out["events"] = std::move(list);
  out["winner"] = winner >= 0 ? json::OrderedJson(winner) : json::OrderedJson(nullptr);
  out["winner_name"] = winner >= 0 ? json::OrderedJson(names[static_cast<std::size_t>(winner)]) : json::OrderedJson(nullptr);
  json::OrderedJson results = json::OrderedJson::array();
  for (std::size_t i = 0; i < kites.size(); ++i) {
    json::OrderedJson j = json::OrderedJson::object();
    j["kite"] = i;
    j["name"] = names[i];
    j["state"] = matchKiteStateName(kites[i].state);
    j["out_at_s"] = kites[i].outAtS >= 0.0 ? json::OrderedJson(kites[i].outAtS) : json::OrderedJson(nullptr);
    j["cuts"] = kites[i].cuts;
    j["flown_s"] = number(kites[i].flownS);
    j["score"] = number(kites[i].score);
    j["line_wear"] = number(kites[i].lineWearFraction);
    results.push_back(std::move(j));
  }
  out["results"] = std::move(results);
  return out;
}

}  // namespace tako::sim
