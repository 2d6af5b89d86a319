#pragma once
/// sim/Scenario: the definition of one run — how long, which environment and wind,
/// which kites on which lines, and how each flyer's hand moves. Read from
/// content/scenarios/*.json (docs/scenario-format.md). The environment and each
/// kite are named content (resolved by the assets module) or given inline.

#include "tako/core/Json.h"
#include "tako/core/Math.h"
#include "tako/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tako::sim {

/// A reference to content: a name under content/<kind>/ or an inline JSON object.
struct ContentRef {
  std::string name;            ///< e.g. "flat-field"; empty when inline
  json::Json inlineObject;     ///< the inline definition when `name` is empty
  std::string sourceFile;      ///< the file the reference was written in (for errors)
  std::string fieldPath;       ///< its path there, e.g. "kites[0].kite"
  bool isInline() const { return name.empty(); }
};

/// One thing the flyer's hand does. Several may follow each other in time.
struct ControlDef {
  enum class Kind { Hold, Pull, Reel, Script };
  Kind kind = Kind::Hold;
  double startS = 0.0;                 ///< when it begins (s from the start of the run)
  double durationS = 0.0;              ///< how long it lasts (s); 0 = to the end of the run
  Vec3 velocityMps = Vec3::Zero();     ///< pull: the hand's velocity (world, m/s)
  double reelRateMps = 0.0;            ///< reel: line paid out (+) or reeled in (−) (m/s)
  struct Key {
    double timeS = 0.0;                ///< s from the start of the run
    Vec3 handM = Vec3::Zero();         ///< hand position (world, m)
  };
  std::vector<Key> keys;               ///< script: time-keyed hand positions, strictly increasing time
};

/// How a kite starts: held up by a helper downwind of the flyer on a straight line,
/// then let go (the "helper's toss").
struct LaunchDef {
  double elevationDeg = 30.0;   ///< angle of the line above the horizontal at release (deg)
  double azimuthDeg = 0.0;      ///< angle of the line from the downwind direction, about +Y (deg)
  double rollDeg = 0.0;         ///< the kite's roll about its own chord at release (deg)
  double angleOfAttackDeg = 20.0;  ///< the sail's angle to the wind at release (deg)
};

/// One kite in the run and the line it flies on.
struct KiteSlotDef {
  ContentRef kite;
  double lineLengthM = 30.0;           ///< string length at the start (m)
  Vec3 handM = Vec3(0.0, 1.5, 0.0);    ///< the flyer's hand at the start (world, m)
  std::vector<ControlDef> controls;    ///< what the hand does, in time order (empty: hold)
  LaunchDef launch;
};

/// How a kite's line wears another it saws against and is worn by it (kenka-dako).
struct LineWearDef {
  double abrasiveness = 0.1;   ///< (–) the other line's wear grows by this × normal force × sliding speed
  double cutStrengthNm = 20.0; ///< wear a segment takes before it parts (N m)
};

/// Overrides of the environment's wind, each optional.
struct WindOverrideDef {
  std::optional<double> speedMps;        ///< mean speed at the reference height (m/s)
  std::optional<double> directionDeg;    ///< direction the wind blows toward (0 = +X, 90 = +Z)
  std::optional<double> gustAmplitude;   ///< gust standard deviation as a fraction of the mean speed
  std::optional<double> gustTimeScaleS;  ///< gust correlation time (s)
};

struct ScenarioDef {
  std::string name;
  std::string description;
  double durationS = 10.0;     ///< simulated time (s)
  double dtS = 0.001;          ///< fixed step (s)
  int windSubsteps = 10;       ///< physics steps per wind-grid step
  std::uint64_t seed = 0;      ///< seeds every random source of the run
  ContentRef environment;
  WindOverrideDef wind;
  std::vector<KiteSlotDef> kites;
  std::string sourceFile;      ///< where it was read from
};

/// Reads a scenario from parsed JSON; `file` names it in errors.
Result<ScenarioDef> parseScenario(const json::Json& document, const std::string& file);
/// Reads a scenario file.
Result<ScenarioDef> loadScenarioFile(const std::filesystem::path& path);

/// The hand's scripted position and reel rate at time t from its controls
/// (pull integrates the velocity; script interpolates linearly between keys).
struct HandScript {
  Vec3 handM;          ///< target hand position (world, m)
  double reelRateMps;  ///< line paid out (+) or in (−) (m/s)
};
HandScript evaluateControls(const KiteSlotDef& slot, double timeS);

}  // namespace tako::sim
