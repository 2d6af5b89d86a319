#pragma once
// game/Game: tako-game itself — the window, the renderer and the ImGui layer on the
// main thread at the display's rate, the simulation on its own thread at its fixed
// step (SimRunner), and the haptic servo loop on a third (ServoLoop), with the player's
// device behind it. None waits for another: the simulation and the servo loop meet in
// a lock-free HandExchange, the renderer takes the latest snapshots from a triple
// buffer and draws the blend of the two newest.
// With --screenshot the same loop runs in lockstep (the simulation advanced on the
// main thread by one frame's worth of steps per frame) so a capture is repeatable.
// With --match it plays kenka-dako: the runner steps a sim::Match, each person at the
// machine has their own device, servo loop and HandExchange (player 1 the mouse and
// keyboard, further players game controllers in order of connection, or OSC devices),
// the AI kites fly themselves, the match camera keeps every kite in frame, a HUD card
// per flyer and a results screen at the end (MatchMode.h).

#include "FreeFlight.h"
#include "GameOptions.h"
#include "MatchMode.h"
#include "SimRunner.h"

#include "tako/assets/MatchLoader.h"
#include "tako/debug/DebugUi.h"
#include "tako/debug/Overlays.h"
#include "tako/haptics/Haptics.h"
#include "tako/render/Render.h"

#include <memory>
#include <string>
#include <vector>

namespace tako::game {

/// What a headless real-time run measured.
struct PlayStats {
  double wallS = 0.0;             ///< real time played (s)
  std::uint64_t frames = 0;
  double meanFrameMs = 0.0;       ///< frame time, main loop (ms)
  std::uint64_t simSteps = 0;
  std::uint64_t expectedSteps = 0;///< wall time / dt
  std::uint64_t doubledSteps = 0, droppedSteps = 0;
  double simUsPerStep = 0.0;
  double hapticHz = 0.0;
  std::uint64_t glErrors = 0;
  bool simRealtime = false;       ///< the sim thread ran with SCHED_FIFO
};

class Game {
 public:
  /// Opens the window (hidden for captures and headless runs), builds the world and
  /// the renderer. Bad names and devices fall back with a warning (warnings());
  /// the error is only for what the game cannot run without (no display, no GL).
  static Result<std::unique_ptr<Game>> create(const GameOptions& options);
  ~Game();
  Game(const Game&) = delete;
  Game& operator=(const Game&) = delete;

  /// Plays until the window closes (interactive), or captures (--screenshot), or plays
  /// headless (--headless). Returns the process exit code.
  int run();

  /// Lockstep: renders `frames` frames, advancing the simulation 1/60 s per frame.
  void runLockstep(int frames);
  /// Steps the simulation `seconds` of simulated time at once (no frames; captures, benches).
  void advanceSimulation(double seconds);
  /// Draws one frame of the current state (no simulation step) and waits for the GPU.
  void drawFrame();
  /// Real time with threads, headless, for `seconds` of wall time.
  PlayStats runRealtime(double seconds);

  const std::vector<std::string>& warnings() const { return m_warnings; }
  render::Renderer& renderer() { return *m_renderer; }
  /// The last frame drawn (ImGui included).
  render::Image capture() const { return m_renderer->readPixels(); }
  /// The snapshot the last frame showed.
  const sim::WorldSnapshot& shownSnapshot() const { return m_view; }
  /// The camera of the last frame.
  const render::Camera& shownCamera() const { return m_camera; }
  debug::OverlaySet& overlays() { return m_overlays; }
  void setCamera(render::CameraMode mode) { m_cameraMode = mode; }
  render::CameraMode camera() const { return m_cameraMode; }
  std::string deviceName() const;
  /// Switches the input device ("mouse", "controller", "osc"); on failure keeps the
  /// mouse and says why in the returned error.
  Status useDevice(const std::string& name);

  // ---- kenka-dako (--match) ----
  bool matchMode() const { return m_matchMode; }
  /// The match as played: the file's, with the pilots the game settled on (a person
  /// without a device is flown by an AI). Null in free flight.
  const sim::MatchDef* matchDef() const { return m_matchMode ? &m_match.match : nullptr; }
  /// The kites people fly (each has a device), in player order.
  std::vector<std::size_t> humanKites() const;
  /// The match state of the last frame (inactive in free flight).
  const MatchState& matchState() const { return m_matchState; }
  /// The results screen is up: the match is decided and a few seconds have passed.
  bool resultsShown() const;
  /// The HUD and the results the last frame showed (or would show without ImGui; the
  /// results are empty until resultsShown()).
  const debug::MatchHudData& shownMatchHud() const { return m_matchHud; }
  const debug::MatchResultsData& shownResults() const { return m_results; }
  /// Starts the match again from the launch, same pilots and devices (R).
  Status replayMatch();

 private:
  /// One person's kite in a match: their device and its servo loop.
  struct Human {
    std::size_t kite = 0;
    int player = 1;                                 // 1-based
    std::unique_ptr<haptics::Device> owned;         // null for the mouse (m_mouse)
    haptics::Device* device = nullptr;
    std::unique_ptr<haptics::HandExchange> exchange;
    std::unique_ptr<haptics::ServoLoop> servo;
    bool seenConnected = false;
    bool lost = false;
  };
  Status startMatch();
  Result<std::unique_ptr<sim::Match>> buildMatch() const;
  void openHumanDevices();
  void checkHumanDevices();
  void matchUi();
  explicit Game(const GameOptions& options);
  Status init();
  Status startFlight(const GameOptions& options);
  void applyKiteLooks();
  void showFlight();
  void frame(double nowS, bool lockstep);
  void handleEvents(bool& quit);
  void checkDevice(double nowS);
  void warn(const std::string& message);
  double nowS() const;
  /// A window size (px) at the 3D render scale.
  int scaled(int px) const;
  /// `def` for a servo loop on `device`: the mouse's loop does not spin before its deadlines.
  haptics::ServoDef servoDefFor(const haptics::Device& device, haptics::ServoDef def) const;

  GameOptions m_options;
  std::vector<std::string> m_warnings;
  std::unique_ptr<render::Window> m_window;
  std::unique_ptr<render::Renderer> m_renderer;
  std::unique_ptr<debug::DebugUi> m_ui;
  FreeFlightWorld m_flight;
  std::unique_ptr<SimRunner> m_sim;
  haptics::HandExchange m_exchange;
  haptics::MouseKeyboardDevice m_mouse;
  std::unique_ptr<haptics::Device> m_otherDevice;
  haptics::Device* m_device = nullptr;
  std::unique_ptr<haptics::ServoLoop> m_servo;
  haptics::ServoDef m_servoDef;
  bool m_realtime = false;
  bool m_deviceSeenConnected = false;

  sim::WorldSnapshot m_prev, m_cur, m_view, m_fresh;
  double m_curArrivalS = 0.0;
  std::shared_ptr<const fluid::WindSnapshot> m_lastWind;
  render::CameraMode m_cameraMode = render::CameraMode::Flyer;
  render::OrbitState m_orbit;
  render::Camera m_camera;
  bool m_orbitDragging = false;
  debug::OverlaySet m_overlays;
  debug::OverlayContext m_overlayContext;
  DebugDrawQueue m_debugQueue;
  DebugFrame m_debugFrame;
  debug::History m_tension, m_altitude, m_alpha;
  std::vector<debug::CoefficientCurves> m_curves;
  debug::MenuState m_menu;
  double m_frameMs = 0.0;
  double m_lastFrameS = 0.0;
  double m_hapticHz = 0.0;
  std::uint64_t m_lastServoTicks = 0;
  double m_lastServoSampleS = 0.0;
  std::uint64_t m_frames = 0;

  bool m_matchMode = false;
  assets::LoadedMatch m_match;
  std::vector<Human> m_humans;
  std::vector<std::string> m_pilotLabels;  // per kite
  MatchState m_matchState;
  std::size_t m_eventsAnnounced = 0;
  render::MatchCamera m_matchCamera;
  debug::MatchHudData m_matchHud;
  debug::MatchResultsData m_results;
  std::size_t m_focusKite = 0;             // the flyer and chase cameras follow this kite (player 1's)
  bool m_quitRequested = false;
  bool m_sdlControllers = false;
};

}  // namespace tako::game
