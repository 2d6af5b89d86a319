#include "MatchMode.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace tako::game {
namespace {

std::string nameOf(const std::vector<std::string>& names, int kite) {
  if (kite >= 0 && static_cast<std::size_t>(kite) < names.size()) return names[static_cast<std::size_t>(kite)];
  return "kite " + std::to_string(kite + 1);
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f s", s);
  return text;
}

std::vector<std::string> namesOf(const sim::MatchDef& def) {
  std::vector<std::string> names;
  for (const auto& k : def.kites) names.push_back(k.name);
  return names;
}

}  // namespace

Color teamColour(const std::string& name, std::size_t index) {
  struct Named {
    const char* name;
    Color colour;
  };
  // Strong, distinct hues that read against sky and grass.
  static const std::array<Named, 11> kNamed = {{{"red", {0.90f, 0.16f, 0.12f, 1}},
                                                 {"blue", {0.15f, 0.35f, 0.95f, 1}},
                                                 {"orange", {1.00f, 0.55f, 0.05f, 1}},
                                                 {"yellow", {0.98f, 0.86f, 0.10f, 1}},
                                                 {"green", {0.15f, 0.75f, 0.25f, 1}},
                                                 {"violet", {0.60f, 0.25f, 0.90f, 1}},
                                                 {"purple", {0.55f, 0.20f, 0.70f, 1}},
                                                 {"pink", {1.00f, 0.45f, 0.70f, 1}},
                                                 {"cyan", {0.10f, 0.80f, 0.90f, 1}},
                                                 {"white", {0.95f, 0.95f, 0.95f, 1}},
                                                 {"black", {0.15f, 0.15f, 0.15f, 1}}}};
  for (const Named& n : kNamed)
    if (name == n.name) return n.colour;
  return kNamed[index % 6].colour;
}

void applyPlayerCount(sim::MatchDef& def, int players) {
  if (players < 0) return;
  for (std::size_t i = 0; i < def.kites.size(); ++i)
    def.kites[i].pilot.kind = static_cast<int>(i) < players ? sim::PilotDef::Kind::Player : sim::PilotDef::Kind::Ai;
}

std::vector<std::size_t> humanKites(const sim::MatchDef& def) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < def.kites.size(); ++i)
    if (def.kites[i].pilot.kind == sim::PilotDef::Kind::Player) out.push_back(i);
  return out;
}

std::vector<std::string> deviceKinds(std::size_t humans, const std::string& firstDevice, const std::vector<std::string>& requested) {
  std::vector<std::string> out;
  for (std::size_t h = 0; h < humans; ++h) {
    if (h < requested.size()) out.push_back(requested[h]);
    else out.push_back(h == 0 ? firstDevice : "controller");
  }
  return out;
}

std::string describeEvent(const sim::MatchEvent& e, const std::vector<std::string>& names) {
  const std::string at = " at " + seconds(e.timeS);
  switch (e.type) {
    case sim::MatchEvent::Type::Cut:
      if (e.by >= 0) return nameOf(names, e.by) + " cut " + nameOf(names, e.kite) + at;
      return nameOf(names, e.kite) + "'s line parted" + at;
    case sim::MatchEvent::Type::Grounded: return nameOf(names, e.kite) + " hit the ground" + at;
    case sim::MatchEvent::Type::Winner: return nameOf(names, e.kite) + " wins";
    case sim::MatchEvent::Type::TimeUp: return "time up" + at;
  }
  return "?";
}

debug::MatchHudData makeMatchHud(const MatchState& state, const sim::MatchDef& def, const std::vector<std::string>& pilots,
                                 const sim::WorldSnapshot* live, std::size_t maxEvents) {
  debug::MatchHudData hud;
  hud.matchName = def.scenario.name;
  hud.simTimeS = state.timeS;
  const double end = state.finished ? state.finishTimeS : state.timeS;
  hud.timeLeftS = std::max(0.0, state.timeLimitS - end);
  const std::vector<std::string> names = namesOf(def);
  for (std::size_t i = 0; i < state.kites.size() && i < def.kites.size(); ++i) {
    const sim::MatchKiteStatus& s = state.kites[i];
    debug::MatchPlayerHud p;
    p.name = def.kites[i].name;
    p.colour = teamColour(p.name, i);
    p.pilot = i < pilots.size() ? pilots[i] : "";
    p.tensionN = s.tensionAtHandN;
    p.lineWearFraction = s.lineWearFraction;
    // The crossing is the match's own reading of the step (the view on screen is a blend
    // of two snapshots and carries no contacts); it stops with the match.
    p.inContact = !state.finished && s.inContact && s.state == sim::MatchKiteStatus::State::Flying;
    if (live != nullptr && i < live->kites.size()) {
      p.tensionN = live->kites[i].sample.tensionAtHandN;
      // A line's wear only grows; after a cut the physics reads the pieces afresh, so the
      // match's figure (frozen at the deciding step, 1 for the cut line) is the floor.
      p.lineWearFraction = std::max(s.lineWearFraction, live->kites[i].lineWearFraction);
    }
    switch (s.state) {
      case sim::MatchKiteStatus::State::Flying: p.status = state.finished && state.winner == static_cast<int>(i) ? "WINNER" : "flying"; break;
      case sim::MatchKiteStatus::State::Cut: p.status = "CUT"; break;
      case sim::MatchKiteStatus::State::Grounded: p.status = "grounded"; break;
    }
    p.out = s.state != sim::MatchKiteStatus::State::Flying;
    hud.players.push_back(std::move(p));
  }
  const std::size_t first = state.events.size() > maxEvents ? state.events.size() - maxEvents : 0;
  for (std::size_t e = first; e < state.events.size(); ++e) hud.events.push_back(describeEvent(state.events[e], names));
  return hud;
}

debug::MatchResultsData makeResults(const MatchState& state, const sim::MatchDef& def) {
  debug::MatchResultsData r;
  const std::vector<std::string> names = namesOf(def);
  r.title = state.winner >= 0 ? nameOf(names, state.winner) + " wins" : "a draw";
  // How it ended: the events other than the winner's, in order.
  for (const sim::MatchEvent& e : state.events) {
    if (e.type == sim::MatchEvent::Type::Winner) continue;
    r.subtitle += (r.subtitle.empty() ? "" : "; ") + describeEvent(e, names);
  }
  for (std::size_t i = 0; i < state.kites.size() && i < def.kites.size(); ++i) {
    const sim::MatchKiteStatus& s = state.kites[i];
    debug::MatchResultRow row;
    row.name = def.kites[i].name;
    row.colour = teamColour(row.name, i);
    row.state = sim::matchKiteStateName(s.state);
    row.outAtS = s.outAtS;
    row.cuts = s.cuts;
    row.flownS = s.flownS;
    row.score = s.score;
    row.winner = state.winner == static_cast<int>(i);
    r.rows.push_back(std::move(row));
  }
  return r;
}

}  // namespace tako::game
