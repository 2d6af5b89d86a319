#pragma once
/// tools/stress/StressCase: the stress matrix's cases and their checks. A case is drawn
/// from one seed (wind 0–25 m/s with gusts, line 5–300 m, dt 0.5–4 ms, hand yanks up to
/// 20 m/s, reeling out to the reel's limit and back in to the shortest line, one of the
/// built-in kites and environments), written as an ordinary scenario file, and flown
/// through the same path as `./tako sim` (sim::parseScenario → assets::resolveScenario →
/// sim::World). Each run must end finite, with the strain within the 1 % limit and the
/// tension within a physical bound derived from the run's own airspeeds (docs/robustness.md).
/// Used by tako-stress and by tests/robust; knows nothing of either.

#include "tako/core/Heightfield.h"
#include "tako/core/Json.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tako::stress {

/// An environment's ground and where its flyer stands, for the launch check of makeCase.
struct LaunchGround {
  Heightfield terrain;
  double flyerXM = 0.0, flyerZM = 0.0;  ///< the flyer's spot on the ground (world, m)
};

/// The built-in content a case may use (names under content/kites and content/environments), sorted.
struct Catalog {
  std::vector<std::string> kites;
  std::vector<std::string> environments;
  std::vector<LaunchGround> grounds;  ///< one per environment, in the same order
};

/// Lists content/kites/*.json, content/kites/*/kite.json and content/environments/*.json,
/// and loads each environment's ground (an environment that does not load is an error).
Result<Catalog> listCatalog();

/// How cases are drawn.
struct CaseOptions {
  double holdDurationS = 15.0;   ///< length of a case without a reel phase (s)
  double reelProbability = 0.5;  ///< chance that a case reels out to the limit and back in (–)
};

/// One hand yank: the hand moves at `velocityMps` (world, m/s) from `startS` for `durationS`.
struct Yank {
  double startS = 0.0;
  double durationS = 0.0;
  double velocity[3] = {0.0, 0.0, 0.0};
};

/// One stress case: everything that the seed decides.
struct StressCase {
  std::uint64_t seed = 0;
  std::string kite;
  std::string environment;
  double windSpeedMps = 0.0;      ///< mean speed at the reference height (m/s)
  double windDirectionDeg = 0.0;  ///< direction the wind blows toward (deg)
  double gustAmplitude = 0.0;     ///< gust standard deviation / mean speed (–)
  double gustTimeScaleS = 3.0;    ///< gust correlation time (s)
  double lineLengthM = 30.0;      ///< line at launch (m)
  double dtS = 0.001;             ///< fixed step (s)
  int windSubsteps = 10;          ///< physics steps per wind step (so the wind steps every ≈ 10 ms)
  double launchElevationDeg = 40.0;
  double launchAzimuthDeg = 0.0;
  std::vector<Yank> yanks;
  double reelRateMps = 0.0;                            ///< 0: no reel phase; else the rate out and back in (m/s)
  double reelOutStartS = 0.0, reelOutDurationS = 0.0;  ///< paying out, past the reel's limit (s)
  double reelInStartS = 0.0, reelInDurationS = 0.0;    ///< reeling in, past the shortest line (s)
  double durationS = 15.0;                             ///< simulated time (s)
};

/// Draws the case of `seed`. The kite is catalog.kites[seed mod K] and the environment
/// catalog.environments[(seed / K) mod E], so any K·E consecutive seeds fly every pair.
/// The launch elevation drawn (20–60°) is raised in 5° steps while the launched kite would
/// be less than kLaunchClearanceM above the ground under it (a short line toward the
/// hill's slope), as the helper holding it would lift it; sim::World refuses a kite that
/// starts inside the ground, and such a case would test nothing.
StressCase makeCase(std::uint64_t seed, const Catalog& catalog, const CaseOptions& options = {});

/// The case as a scenario file (content/scenarios format), replayable with `./tako sim`.
json::OrderedJson toScenarioJson(const StressCase& c);

/// The case a scenario file written by toScenarioJson holds (tests/robust/cases/: the
/// failing cases kept whatever the generator becomes). Errors: a field is missing or of the
/// wrong type, or the file holds controls toScenarioJson never writes.
Result<StressCase> caseFromScenarioJson(const json::Json& scenario, const std::string& file);

/// What one run gave, and which checks failed.
struct CaseResult {
  bool built = false;                 ///< the scenario resolved and the world was built
  std::string status;                 ///< the world's status name ("ok", "nan", "diverged") or the build error
  std::vector<std::string> failures;  ///< one line per failed check (empty: the run passed)
  double simTimeS = 0.0;
  std::uint64_t steps = 0;
  double maxStrain = 0.0;         ///< worst segment strain over the run (–)
  double maxTensionN = 0.0;       ///< worst filtered tension at hand or kite (N)
  double tensionBoundN = 0.0;     ///< the bound it was held to (N)
  double steadyBoundN = 0.0;      ///< that bound's aerodynamic, line-drag and weight part alone, doubled (N)
  double maxAirspeedMps = 0.0;    ///< worst kite airspeed (m/s)
  double airspeedBoundMps = 0.0;  ///< the bound that was held to (m/s)
  double maxWindMps = 0.0;        ///< strongest wind met at the kite (m/s)
  double minLineOutM = 0.0, maxLineOutM = 0.0;  ///< line paid out, extremes over the run (m)
  double wallTimeS = 0.0;
  bool passed() const { return built && failures.empty(); }
};

/// How far above the ground under it the launched kite's bridle must be (m): more than
/// any built-in kite's half span plus its bridle's length, so that the whole kite is clear.
inline constexpr double kLaunchClearanceM = 3.0;

/// The 1 % extension limit with the projection's round-off (the same bound as tests/scenarios).
inline constexpr double kStrainLimit = 0.01 + 1e-6;

/// Flies the case and checks it.
CaseResult runCase(const StressCase& c);

/// A one-line description of a case (kite, environment, wind, line, dt, yanks, reel).
std::string describe(const StressCase& c);
/// The command that replays this case.
std::string replayCommand(const StressCase& c);

}  // namespace tako::stress
