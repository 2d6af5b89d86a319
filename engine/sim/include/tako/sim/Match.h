#pragma once
/// sim/Match: kenka-dako (喧嘩凧), fighting kites. A match is a scenario with 2 to 6
/// kites, each flown by a player or an AI pilot on a cotton or glass-coated (bidoro)
/// line, a time limit and rules: a kite is out when its string is cut or when it touches
/// the ground; the last kite flying wins; the score counts cuts and survival time. The
/// match steps a World, drives the AI pilots through the same hand input a player uses
/// (World::setHandInput), applies the rules and records events (cut, grounded, winner,
/// time_up). It reads no files (assets/MatchLoader does) and draws nothing.
///
/// For the game: create a Match from a loaded MatchDef; each frame, for every player kite
/// call setPlayerInput(i, hand, reel), then step() at the fixed rate until finished();
/// read kiteStatus(i) for each HUD (status, tension, line wear, score), events() for
/// announcements (a new event each time a cut or grounding happens) and world().snapshot()
/// for the view (KiteView::cut, freeString, stringWearFraction; WorldSnapshot::contacts).

#include "tako/core/Json.h"
#include "tako/core/Result.h"
#include "tako/core/Rng.h"
#include "tako/sim/Pilot.h"
#include "tako/sim/Runner.h"
#include "tako/sim/Scenario.h"
#include "tako/sim/World.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace tako::sim {

/// The line types of a match.
enum class LineType { Cotton, Bidoro };
const char* lineTypeName(LineType type);
/// What each line type does in the wear model (docs/kenka.md): plain cotton abrades
/// little (0.1) and parts after 8 N m of wear; glass-coated bidoro abrades ten times as
/// hard (1.0) and, the coating making it tougher, parts after 15 N m.
LineWearDef lineMaterial(LineType type);

/// Who flies a kite.
struct PilotDef {
  enum class Kind { Player, Ai };
  Kind kind = Kind::Ai;
  double difficulty = 0.5;  ///< AI skill, 0 (novice) to 1 (master) (–)
};

/// One kite of a match beyond its scenario slot (which holds kite, line length, hand, launch).
struct MatchKiteDef {
  std::string name;                  ///< the flyer's name in events and results ("red", "player 1")
  LineType line = LineType::Cotton;
  PilotDef pilot;
};

struct MatchRulesDef {
  bool groundIsOut = true;       ///< a kite that touches the ground is out
  double graceS = 3.0;           ///< no kite is out for touching the ground before this (s): the launch
  double pointsPerCut = 100.0;   ///< score for each opponent's string cut
  double pointsPerS = 1.0;       ///< score for each second flown before being out (or the end)
};

/// A whole match: the scenario (its duration_s is the time limit) and the match's own fields.
struct MatchDef {
  ScenarioDef scenario;
  std::vector<MatchKiteDef> kites;  ///< one per scenario.kites, in order
  MatchRulesDef rules;
};

/// Reads a match from parsed JSON (docs/match-format.md); `file` names it in errors.
Result<MatchDef> parseMatch(const json::Json& document, const std::string& file);
/// Whether a document is a match (it has time_limit_s) rather than a plain scenario.
bool isMatchDocument(const json::Json& document);

/// Something that happened in a match.
struct MatchEvent {
  enum class Type { Cut, Grounded, Winner, TimeUp };
  double timeS = 0.0;
  Type type = Type::Cut;
  int kite = -1;  ///< whose (the winner's for Winner; −1 for TimeUp and for a draw)
  int by = -1;    ///< for Cut: whose string sawed it through (−1 if none)
};
const char* matchEventName(MatchEvent::Type type);

/// A kite's state in the match, for HUDs and results.
struct MatchKiteStatus {
  enum class State { Flying, Cut, Grounded };
  State state = State::Flying;
  double outAtS = -1.0;           ///< when it went out (s), −1 while flying
  int cuts = 0;                   ///< opponents' strings it cut
  double flownS = 0.0;            ///< time flown before being out (s)
  double score = 0.0;             ///< cuts × pointsPerCut + flownS × pointsPerS
  double lineWearFraction = 0.0;  ///< its most worn segment, wear / strength (–, 0–1)
  double tensionAtHandN = 0.0;    ///< the pull on the flyer's hand (N), filtered
  bool inContact = false;         ///< its string touches another this step
};
const char* matchKiteStateName(MatchKiteStatus::State state);

class Match {
 public:
  /// Builds the match's world from `world` (resolved from def.scenario by assets) with
  /// each kite's line material filled in.
  static Result<std::unique_ptr<Match>> create(const MatchDef& def, WorldDef world);

  /// A player's hand for kite i (relative to the flyer's standing point, m, world axes)
  /// and reel rate (m/s); ignored for AI kites. Holds until changed.
  void setPlayerInput(std::size_t kite, const Vec3& handFromFlyerM, double reelRateMps);

  /// One fixed step: AI pilots → world → rules. After the match is finished it does nothing.
  RunStatus step();
  bool finished() const { return m_finished; }
  /// The winner's kite index, −1 while playing or for a draw.
  int winner() const { return m_winner; }
  std::span<const MatchEvent> events() const { return m_events; }
  const MatchKiteStatus& kiteStatus(std::size_t kite) const { return m_status[kite]; }
  std::size_t kiteCount() const { return m_status.size(); }
  const MatchDef& def() const { return m_def; }
  World& world() { return *m_world; }
  const World& world() const { return *m_world; }

 private:
  Match(const MatchDef& def, std::unique_ptr<World> world);
  void applyRules();
  void finish(int winner);

  MatchDef m_def;
  std::unique_ptr<World> m_world;
  std::vector<std::unique_ptr<AiPilot>> m_pilots;  // null for players
  std::vector<MatchKiteStatus> m_status;
  std::vector<MatchEvent> m_events;
  bool m_finished = false;
  int m_winner = -1;
};

/// A headless match's result: the run summary plus events, winner and scores.
struct MatchSummary {
  RunSummary run;
  std::vector<MatchEvent> events;
  int winner = -1;
  std::vector<std::string> names;
  std::vector<MatchKiteStatus> kites;
  json::OrderedJson toJson() const;
};

/// Plays a match to its end (a winner, a draw, or the time limit) or until the world fails.
MatchSummary runMatch(Match& match, const RunOptions& options = {});

}  // namespace tako::sim
