#pragma once
// game/MatchMode: kenka-dako in the game — which kites the people at the machine fly
// and on what device, the kites' colours, and what the HUD and the results screen say,
// all from the match's published state (SimRunner's MatchState). Pure functions of
// their inputs, so the tests check what a player would read.

#include "SimRunner.h"

#include "tako/core/DebugDraw.h"
#include "tako/debug/DebugUi.h"
#include "tako/sim/Match.h"

#include <string>
#include <vector>

namespace tako::game {

/// A kite's colour: the flyer's name when it names one ("red", "blue", "orange",
/// "yellow", "green", "violet", "purple", "white", "black", "pink", "cyan"), else a
/// six-colour palette by kite index.
Color teamColour(const std::string& name, std::size_t index);

/// Makes the first `players` kites of the match human (pilot "player") and the rest
/// AI (keeping each AI's difficulty; a kite the file gave a player keeps its default
/// 0.5). `players` < 0 leaves the file's pilots as they are.
void applyPlayerCount(sim::MatchDef& def, int players);

/// The kites that people fly, in order (player 1 first).
std::vector<std::size_t> humanKites(const sim::MatchDef& def);

/// The device kind each human uses, in order: `requested` (from --devices) where given,
/// else player 1 `firstDevice` (--device, the mouse by default) and every further
/// player a game controller.
std::vector<std::string> deviceKinds(std::size_t humans, const std::string& firstDevice, const std::vector<std::string>& requested);

/// One line per event for the HUD and the notices: "blue cut red at 42 s",
/// "green hit the ground at 50 s", "red wins", "time up".
std::string describeEvent(const sim::MatchEvent& event, const std::vector<std::string>& names);

/// The match HUD for `state`: one card per kite (name, colour, pilot — `pilots[i]` says
/// who flies kite i, "player 1 · mouse+keyboard" or "AI 0.7" — tension, line wear,
/// status), the time left, and the last `maxEvents` events. With `live` (the snapshot
/// on screen) the tension and the wear come from it — they go on changing after the
/// match is decided (a cut flyer's pull drops to the limp line's weight), while the
/// match's own statuses stop at the deciding step.
debug::MatchHudData makeMatchHud(const MatchState& state, const sim::MatchDef& def, const std::vector<std::string>& pilots,
                                 const sim::WorldSnapshot* live = nullptr, std::size_t maxEvents = 4);

/// The results screen for a finished match: the winner (or a draw), how it ended, and
/// per kite its state, when it went out, its cuts, its survival time and its score.
debug::MatchResultsData makeResults(const MatchState& state, const sim::MatchDef& def);

}  // namespace tako::game
