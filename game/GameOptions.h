#pragma once
// game/GameOptions: the command line of tako-game (docs/game.md lists every option).

#include "tako/core/Result.h"
#include "tako/render/Camera.h"

#include <optional>
#include <string>
#include <vector>

namespace tako::game {

/// What the player chose (command line or menu).
struct GameOptions {
  std::vector<std::string> kites{"rectangle"};  ///< one flyer per kite, side by side
  std::string environment = "flat-field";
  std::optional<double> windSpeedMps;           ///< at the reference height (m/s); default: the environment's
  std::optional<double> windDirectionDeg;       ///< toward (deg; 0 = +X)
  std::optional<double> gustAmplitude;          ///< fraction of the mean speed
  double lineLengthM = 30.0;                    ///< string at launch (m)
  std::string device = "mouse";                 ///< mouse | controller | osc
  int oscPort = 0;                              ///< osc: UDP port (0 = any free one, printed)
  render::CameraMode camera = render::CameraMode::Flyer;
  bool cameraGiven = false;                     ///< --camera was given (else a match starts in the match view)
  std::vector<std::string> overlays;            ///< overlay names to switch on
  std::string scenario;                         ///< a scenario file instead of free flight
  std::string match;                            ///< a kenka-dako match file (content/matches) instead of free flight
  int players = -1;                             ///< match: the first N kites flown by people, the rest by AI (−1: as the file says)
  std::vector<std::string> devices;             ///< match: each person's device in order (mouse|controller|osc); default --device, then controllers
  std::string kiteTexture;                      ///< a PNG painted on kite 0 instead of its built-in painting
  int widthPx = 1280, heightPx = 720;
  // Headless capture.
  std::string screenshot;                       ///< write the last frame here and exit
  int frames = 90;                              ///< frames rendered before the capture
  double warmupS = 15.0;                        ///< simulated seconds before the first frame (the kite climbs)
  double headlessS = 0.0;                       ///< > 0: play in real time headless this long, print stats, exit
  std::string statsJson;                        ///< with headlessS: write the stats here too
  bool vsync = true;
  int realtimePriority = 20;                    ///< SCHED_FIFO priority for the sim thread (servo +1); 0 = normal scheduling
  double renderScale = 1.0;                     ///< 3D resolution / window resolution (0.25–1); the HUD stays sharp at 1
};

/// Parses argv (without argv[0]); the error names the option and what it needs.
Result<GameOptions> parseOptions(const std::vector<std::string>& args);
/// The usage text.
const char* usageText();

}  // namespace tako::game
