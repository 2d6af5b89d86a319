#pragma once
/// debug/DebugUi: the Dear ImGui layer over the 3D view — the game's HUD (tension
/// gauge, line out, altitude, wind, β_F), the kenka-dako HUD (one card per flyer: name
/// in its colour, tension, line wear, status; time left; the match's events) and its
/// results screen, the overlay panel with a toggle per view,
/// the live plots, the coefficient curves with the operating point, the timings and
/// the 3D views' text labels. ImGui draws into whatever framebuffer is bound when
/// endFrame() runs. One instance per window; not thread-safe (the render thread).

#include "tako/aero/Coefficients.h"
#include "tako/aero/KiteDef.h"
#include "tako/core/DebugDraw.h"
#include "tako/core/Result.h"
#include "tako/debug/Overlays.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct SDL_Window;
union SDL_Event;

namespace tako::debug {

/// A fixed-length history of one value for the plots (oldest first).
class History {
 public:
  explicit History(std::size_t capacity = 600) : m_capacity(capacity) { m_values.reserve(capacity); }
  void add(double value);
  void clear() { m_values.clear(); m_next = 0; }
  /// The values, oldest first (copied into `out`).
  void values(std::vector<float>& out) const;
  std::size_t size() const { return m_values.size(); }
  double latest() const;

 private:
  std::size_t m_capacity;
  std::vector<float> m_values;
  std::size_t m_next = 0;
};

/// What the HUD shows for the kite in hand.
struct HudData {
  std::string kiteName;
  double tensionN = 0.0;             ///< string tension at the hand (N)
  double tensionFullScaleN = 40.0;   ///< the gauge's full scale (N)
  double lineOutM = 0.0;             ///< string paid out (m)
  double altitudeM = 0.0;            ///< kite height above the ground under it (m)
  double windSpeedMps = 0.0;         ///< at the kite (m/s)
  double windDirectionDeg = 0.0;     ///< toward, 0 = +X, 90 = +Z (deg)
  double elevationDeg = 0.0;         ///< β_F: the line's angle above the horizontal at the hand (deg)
  double angleOfAttackDeg = 0.0;
  double simTimeS = 0.0;
  std::string device;
  std::string status;                ///< "" when flying normally, else what is wrong (paused, grounded, …)
};

/// The timings view.
struct TimingData {
  double simUsPerStep = 0.0;         ///< mean wall time of one simulation step (µs)
  double frameMs = 0.0;              ///< mean frame time (ms)
  double hapticHz = 0.0;             ///< servo loop ticks per second (Hz)
  std::uint64_t simSteps = 0, doubledSteps = 0, droppedSteps = 0;
};

/// CL and CD against α for one kite, from its coefficient model.
struct CoefficientCurves {
  std::vector<float> alphaDeg, cl, cd;  ///< sampled 0°–90°
};
/// Samples `def`'s curves (its coefficient model over `tables`); the error is KiteAero's.
Result<CoefficientCurves> makeCurves(const aero::KiteDef& def, const aero::CoefficientTables& tables);

/// The free-flight menu's state: indices into the lists the game passes.
struct MenuState {
  int kite = 0, environment = 0, device = 0, camera = 0;
  float windSpeedMps = 6.0f, windDirectionDeg = 0.0f;
  bool paused = false;
};
/// What the player asked for in the menu this frame.
struct MenuActions {
  bool apply = false;      ///< restart the flight with the menu's kite, environment, wind
  bool reset = false;      ///< relaunch (a helper's toss) with the same choices
  bool step = false;       ///< one simulation step (while paused)
  bool pauseChanged = false;
  bool cameraChanged = false;
  bool deviceChanged = false;
};

/// One flyer's card on the match HUD.
struct MatchPlayerHud {
  std::string name;                  ///< the flyer's name ("red")
  Color colour{1, 1, 1, 1};          ///< its kite's colour
  std::string pilot;                 ///< who flies it ("player 1 · mouse+keyboard", "AI 0.7")
  double tensionN = 0.0;             ///< tension at the hand (N)
  double tensionFullScaleN = 40.0;   ///< the gauge's full scale (N)
  double lineWearFraction = 0.0;     ///< the most worn segment's wear / strength (–, 0–1)
  std::string status;                ///< "flying", "CUT", "grounded", "WINNER"
  bool out = false;                  ///< cut or grounded: the card is dimmed
  bool inContact = false;            ///< its line touches another right now
};

/// The whole match HUD.
struct MatchHudData {
  std::string matchName;
  std::vector<MatchPlayerHud> players;
  double timeLeftS = 0.0;            ///< until the time limit (s)
  double simTimeS = 0.0;
  std::vector<std::string> events;   ///< the latest events, oldest first ("blue cut red at 42 s")
  std::string status;                ///< "" or what is wrong (paused, simulation stopped)
};

/// One row of the results table.
struct MatchResultRow {
  std::string name;
  Color colour{1, 1, 1, 1};
  std::string state;                 ///< "flying", "cut", "grounded"
  double outAtS = -1.0;              ///< when it went out (s), −1 if it never did
  int cuts = 0;                      ///< opponents' strings it cut
  double flownS = 0.0;               ///< survival time (s)
  double score = 0.0;
  bool winner = false;
};

/// The results screen.
struct MatchResultsData {
  std::string title;                 ///< "red wins" or "a draw"
  std::string subtitle;              ///< how it ended ("blue's line cut at 82.2 s")
  std::vector<MatchResultRow> rows;  ///< in match order
};

/// What the player chose on the results screen this frame.
struct MatchResultsActions {
  bool replay = false;
  bool quit = false;
};

class DebugUi {
 public:
  /// Starts ImGui on the window's GL context (current on this thread).
  static Result<std::unique_ptr<DebugUi>> create(SDL_Window* window, void* glContext);
  ~DebugUi();
  DebugUi(const DebugUi&) = delete;
  DebugUi& operator=(const DebugUi&) = delete;

  /// Passes an SDL event to ImGui; true when ImGui wants it (the game should not use it).
  bool processEvent(const SDL_Event& event);
  void beginFrame();
  void hud(const HudData& data);
  /// The kenka-dako HUD: a card per flyer along the bottom, time left and events at the top left.
  void matchHud(const MatchHudData& data);
  /// The results screen, right of the middle of the view (the match goes on behind it).
  MatchResultsActions matchResults(const MatchResultsData& data);
  /// The overlay toggles and the wind slice height; returns true when a toggle changed.
  bool overlayPanel(OverlaySet& overlays, OverlayContext& context);
  MenuActions menu(MenuState& state, const std::vector<std::string>& kites, const std::vector<std::string>& environments,
                   const std::vector<std::string>& devices, const std::vector<std::string>& cameras);
  /// The match's menu (collapsed at first, top left): camera, pause, step, restart
  /// (reported as `reset`). The free flight's kite, environment and device choices do not
  /// apply to a match.
  MenuActions matchMenu(MenuState& state, const std::vector<std::string>& cameras);
  void plots(const History& tensionN, const History& altitudeM, const History& alphaDeg);
  void curves(const CoefficientCurves& curves, double alphaDeg, double cl, double cd);
  void timings(const TimingData& data);
  /// Draws each label of `frame` at its projected position (x right, y down, px); a
  /// label whose point is behind the camera is skipped, and so are those of channel
  /// `skipChannel` (when not null).
  void labels(const DebugFrame& frame, const std::function<std::optional<Vec2>(const Vec3&)>& project, const char* skipChannel = nullptr);
  /// A message line at the top of the screen for `seconds` (warnings the game must show).
  void notify(const std::string& message, double nowS, double seconds = 6.0);
  /// Renders everything built since beginFrame() into the bound framebuffer.
  void endFrame(double nowS);

 private:
  DebugUi() = default;
  bool m_started = false;
  std::string m_message;
  double m_messageUntilS = 0.0;
  std::vector<float> m_scratch;
};

}  // namespace tako::debug
