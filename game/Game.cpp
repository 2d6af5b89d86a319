#include "Game.h"
#include "KiteLooks.h"

#include "tako/assets/ScenarioLoader.h"
#include "tako/core/Log.h"
#include "tako/core/Paths.h"

#include <SDL2/SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

namespace tako::game {
namespace {

constexpr double kFrameDtS = 1.0 / 60.0;  // lockstep frame (s)

std::vector<std::string> contentNames(const std::string& folder, bool withKiteFolders) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(paths::contentDir() / folder, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
    else if (withKiteFolders && entry.is_directory() && std::filesystem::exists(entry.path() / "kite.json"))
      names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

const std::vector<std::string> kDevices{"mouse", "controller", "osc"};
const std::vector<std::string> kCameras{"flyer", "chase", "orbit", "match"};
constexpr int kCameraCount = 4;
// The results wait this long (simulated s) after the deciding step, so the players see
// the cut kite sail off (or the grounded one lie) first.
constexpr double kResultsDelayS = 3.0;

// Tints a kite's look with its team colour: vertex colours multiply the texture, so the
// painting still shows, in the colour of the flyer's name.
void tint(render::MeshData& mesh, const Color& colour) {
  const auto channel = [](std::uint8_t v, float c) {
    return static_cast<std::uint8_t>(std::lround(static_cast<float>(v) * (0.3f + 0.7f * c)));
  };
  if (mesh.colours.size() != mesh.positionsBodyM.size()) mesh.colours.assign(mesh.positionsBodyM.size(), render::Rgba8{255, 255, 255, 255});
  for (render::Rgba8& c : mesh.colours) {
    c[0] = channel(c[0], colour.r);
    c[1] = channel(c[1], colour.g);
    c[2] = channel(c[2], colour.b);
  }
}

int indexIn(const std::vector<std::string>& list, const std::string& name) {
  const auto it = std::find(list.begin(), list.end(), name);
  return it == list.end() ? 0 : static_cast<int>(it - list.begin());
}

}  // namespace

Game::Game(const GameOptions& options) : m_options(options), m_tension(600), m_altitude(600), m_alpha(600) {}

Game::~Game() {
  if (m_servo) m_servo->stop();
  for (Human& h : m_humans)
    if (h.servo) h.servo->stop();
  if (m_sim) m_sim->stop();
  // The runner reads the humans' exchanges: it goes first.
  m_sim.reset();
  for (Human& h : m_humans) {
    h.servo.reset();
    if (h.owned) h.owned->close();
  }
  m_humans.clear();
  if (m_sdlControllers) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  m_servo.reset();
  if (m_otherDevice) m_otherDevice->close();
  m_mouse.close();
  // GL objects go before the window that owns their context.
  m_ui.reset();
  m_renderer.reset();
  m_window.reset();
}

int Game::scaled(int px) const { return std::max(16, static_cast<int>(std::lround(px * m_options.renderScale))); }

double Game::nowS() const { return haptics::ServoLoop::steadyNowS(); }

haptics::ServoDef Game::servoDefFor(const haptics::Device& device, haptics::ServoDef def) const {
  // The mouse renders no force and its motion arrives once a frame, so a tick 50 µs late
  // changes nothing: its loop sleeps to each deadline instead of spinning the last 0.2 ms
  // of every period. That spin was a fifth of a core at real-time priority, taken from
  // llvmpipe's raster threads (measured: the servo thread 20 % CPU, 1 % without).
  if (&device == &m_mouse) def.spinS = 0.0;
  return def;
}

void Game::warn(const std::string& message) {
  m_warnings.push_back(message);
  std::fprintf(stderr, "tako-game: %s\n", message.c_str());
  if (m_ui) m_ui->notify(message, nowS());
}

Result<std::unique_ptr<Game>> Game::create(const GameOptions& options) {
  std::unique_ptr<Game> game(new Game(options));
  TAKO_TRY(game->init());
  return game;
}

Status Game::init() {
  const bool capture = !m_options.screenshot.empty() || m_options.headlessS > 0.0;
  // Captures are always at full resolution.
  if (!m_options.screenshot.empty()) m_options.renderScale = 1.0;
  // A capture needs no display: SDL's offscreen driver renders on llvmpipe.
  if (capture && !render::displayAvailable()) ::setenv("SDL_VIDEODRIVER", "offscreen", 1);
  if (!render::displayAvailable())
    return makeError("", "display",
                     "no display: set DISPLAY (or WAYLAND_DISPLAY) to play, or capture a frame headless with "
                     "--screenshot OUT.png (rendered offscreen on llvmpipe)");
  render::WindowDef wd;
  wd.widthPx = m_options.widthPx;
  wd.heightPx = m_options.heightPx;
  wd.hidden = capture;
  wd.vsync = m_options.vsync && !capture;
  auto window = render::Window::create(wd);
  if (!window) return window.error();
  m_window = std::move(*window);
  log::info("tako-game: ", m_window->glDescription(), " via ", m_window->videoDriver());
  render::RendererDef rd;
  rd.widthPx = scaled(m_options.widthPx);
  rd.heightPx = scaled(m_options.heightPx);
  // Overrides for measuring what each feature costs (docs/render.md, "Measured").
  if (const char* v = std::getenv("TAKO_MSAA")) rd.samples = std::atoi(v);
  if (const char* v = std::getenv("TAKO_SHADOW_PX")) rd.shadowMapPx = std::atoi(v);
  auto renderer = render::Renderer::create(rd);
  if (!renderer) return renderer.error();
  m_renderer = std::move(*renderer);
  auto ui = debug::DebugUi::create(m_window->sdlWindow(), m_window->glContext());
  if (ui) m_ui = std::move(*ui);
  else warn("no ImGui layer (" + ui.error().describe() + "): playing without HUD and panels");
  for (const std::string& name : m_options.overlays)
    if (auto s = m_overlays.set(name, true); !s.ok()) warn(s.error().describe());
  m_cameraMode = m_options.camera;
  TAKO_TRY(m_mouse.open());
  m_device = &m_mouse;
  if (!m_options.match.empty()) {
    if (!m_options.cameraGiven) m_cameraMode = render::CameraMode::Match;
    return startMatch();
  }
  TAKO_TRY(startFlight(m_options));
  // The servo loop starts on the chosen device (the mouse when it cannot be opened).
  if (auto s = useDevice(m_options.device); !s.ok()) warn(s.error().describe());
  return Status::success();
}

// What the view needs of a new flight or match (m_flight.def): its terrain, the kites'
// looks, the overlays' kites and their coefficient curves.
void Game::showFlight() {
  m_renderer->setTerrain(m_flight.def.terrain, [&] {
    render::TerrainStyle style;
    // The coast's sea: the flat ground at the lowest level.
    if (m_flight.def.scenario.environment.name == "coast") style.waterLevelM = m_flight.def.terrain.minHeightM() + 0.05;
    return style;
  }());
  applyKiteLooks();
  m_overlayContext.kites = m_flight.def.kites;
  m_curves.clear();
  for (const auto& kite : m_flight.def.kites) {
    auto curves = debug::makeCurves(kite, m_flight.def.tables);
    m_curves.push_back(curves ? *curves : debug::CoefficientCurves{});
  }
}

Status Game::startFlight(const GameOptions& options) {
  auto flight = buildWorld(options);
  if (!flight) return flight.error();
  for (const auto& w : flight->warnings) warn(w);
  auto world = sim::World::create(flight->def);
  if (!world) return world.error();
  m_flight = std::move(*flight);
  showFlight();
  // The device's centre is the first flyer's hand at launch, relative to where they stand.
  const Vec3 flyer = (*world)->flyerPositionM();
  const Vec3 handStart = m_flight.def.scenario.kites.empty() ? Vec3(0.0, 1.5, 0.0) : m_flight.def.scenario.kites[0].handM;
  m_servoDef = haptics::ServoDef{};
  m_servoDef.mapping.originWorldM = handStart - flyer;
  m_servoDef.realtimePriority = m_options.realtimePriority > 0 ? m_options.realtimePriority + 1 : 0;
  const bool running = m_sim != nullptr;
  if (running) {
    m_sim->replaceWorld(std::move(*world));
  } else {
    m_sim = std::make_unique<SimRunner>(std::move(*world), &m_exchange);
  }
  if (m_servo) {
    // The mapping changed with the flyer's hand: a new servo loop on the same device.
    m_servo->stop();
    m_servo = std::make_unique<haptics::ServoLoop>(*m_device, m_exchange, servoDefFor(*m_device, m_servoDef));
    if (m_realtime) (void)m_servo->start();
  }
  m_sim->latest(m_cur);
  m_prev = m_cur;
  m_view = m_cur;
  m_tension.clear();
  m_altitude.clear();
  m_alpha.clear();
  m_menu.kite = indexIn(contentNames("kites", true), options.kites.empty() ? "rectangle" : options.kites[0]);
  m_menu.environment = indexIn(contentNames("environments", false), m_flight.def.scenario.environment.name);
  m_menu.windSpeedMps = static_cast<float>(m_flight.def.environment.wind.speedMps);
  m_menu.windDirectionDeg = static_cast<float>(m_flight.def.environment.wind.directionDeg);
  m_menu.camera = static_cast<int>(m_cameraMode);
  return Status::success();
}

void Game::applyKiteLooks() {
  m_renderer->clearKiteMeshes();
  for (std::size_t i = 0; i < m_flight.def.kites.size(); ++i) {
    const std::string& name = m_flight.def.kiteNames[i];
    // A painted mesh next to the kite's definition is its look (the shipped kites have
    // one; so does every imported kite); a kite without one gets the built-in painting.
    // In a match each kite wears its flyer's colour.
    const bool tinted = m_matchMode && i < m_match.match.kites.size();
    const Color team = tinted ? teamColour(m_match.match.kites[i].name, i) : Color{};
    if (i != 0 || m_options.kiteTexture.empty()) {
      auto painted = loadPaintedKite(name, m_flight.def.kites[i]);
      if (!painted.ok()) {
        warn(painted.error().describe() + " — drawing the built-in painting");
      } else if (painted->has_value()) {
        if (tinted) tint(**painted, team);
        if (auto s = m_renderer->setKiteMesh(i, std::move(**painted), name); s.ok()) continue;
        else warn(s.error().describe() + " — drawing the built-in painting");
      }
    }
    render::Image texture = render::paintKite(m_flight.def.kites[i], name);
    if (i == 0 && !m_options.kiteTexture.empty()) {
      auto image = render::readImage(m_options.kiteTexture);
      if (image) texture = std::move(*image);
      else warn(image.error().describe() + " — keeping the built-in painting");
    }
    // 24 × 24 vertices: finer than the 16 × 16 sail grid, so the bow reads as a smooth curve.
    render::MeshData mesh = render::makeSailMesh(m_flight.def.kites[i], 24, std::move(texture));
    if (tinted) tint(mesh, team);
    if (auto s = m_renderer->setKiteMesh(i, std::move(mesh), name); !s.ok()) warn(s.error().describe() + " — drawing the plain fallback colour");
  }
}

Result<std::unique_ptr<sim::Match>> Game::buildMatch() const { return sim::Match::create(m_match.match, m_match.world); }

std::vector<std::size_t> Game::humanKites() const {
  std::vector<std::size_t> out;
  for (const Human& h : m_humans) out.push_back(h.kite);
  return out;
}

void Game::openHumanDevices() {
  // Game controllers in order of connection (SDL's joystick order), for players 2 on.
  std::vector<int> controllers;
  if (!m_sdlControllers && SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) == 0) m_sdlControllers = true;
  if (m_sdlControllers)
    for (int j = 0; j < SDL_NumJoysticks(); ++j)
      if (SDL_IsGameController(j) == SDL_TRUE) controllers.push_back(j);
  std::size_t nextController = 0;
  int oscCount = 0;
  const std::vector<std::size_t> people = game::humanKites(m_match.match);
  const std::vector<std::string> kinds = deviceKinds(people.size(), m_options.device, m_options.devices);
  bool mouseTaken = false;
  for (std::size_t h = 0; h < people.size(); ++h) {
    Human human;
    human.kite = people[h];
    human.player = static_cast<int>(h) + 1;
    const std::string& kind = kinds[h];
    std::string why;
    if (kind == "mouse") {
      if (mouseTaken) why = "the mouse is player 1's";
      else {
        human.device = &m_mouse;
        mouseTaken = true;
      }
    } else if (kind == "controller") {
      if (nextController >= controllers.size()) {
        why = "no game controller for them (" + std::to_string(controllers.size()) + " connected, " + std::to_string(nextController) +
              " already taken)";
      } else {
        haptics::ControllerDef def;
        def.joystickIndex = controllers[nextController++];
        auto device = std::make_unique<haptics::ControllerDevice>(def);
        if (auto s = device->open(); s.ok()) human.owned = std::move(device);
        else why = "the controller would not open (" + s.error().describe() + ")";
      }
    } else {
      haptics::OscDeviceDef def;
      def.port = static_cast<std::uint16_t>(m_options.oscPort > 0 ? m_options.oscPort + oscCount : 0);
      ++oscCount;
      auto device = std::make_unique<haptics::OscDevice>(def);
      if (auto s = device->open(); s.ok()) {
        std::fprintf(stderr, "tako-game: player %d's OSC device listening on 127.0.0.1:%u\n", human.player, device->port());
        human.owned = std::move(device);
      } else {
        why = "the OSC device would not open (" + s.error().describe() + ")";
      }
    }
    const std::string kiteName = m_match.match.kites[human.kite].name;
    if (human.owned) human.device = human.owned.get();
    if (human.device == nullptr) {
      // More people than devices: that kite is flown by an AI pilot instead.
      sim::PilotDef& pilot = m_match.match.kites[human.kite].pilot;
      pilot.kind = sim::PilotDef::Kind::Ai;
      warn("player " + std::to_string(human.player) + " (" + kiteName + ") has no " + kind + ": " + why + " — an AI pilot (difficulty " +
           std::to_string(pilot.difficulty).substr(0, 3) + ") flies " + kiteName);
      continue;
    }
    human.exchange = std::make_unique<haptics::HandExchange>();
    m_humans.push_back(std::move(human));
  }
}

Status Game::startMatch() {
  auto loaded = assets::loadMatchFile(m_options.match);
  if (!loaded) return loaded.error();
  m_match = std::move(*loaded);
  m_matchMode = true;
  applyPlayerCount(m_match.match, m_options.players);
  openHumanDevices();
  auto match = buildMatch();
  if (!match) return match.error();
  m_flight = FreeFlightWorld{};
  m_flight.def = m_match.world;
  showFlight();
  // Each person's servo loop: its mapping centred on their own flyer's hand.
  const Vec3 flyer = (*match)->world().flyerPositionM();
  std::vector<HandLink> links;
  for (Human& h : m_humans) {
    haptics::ServoDef def;
    def.mapping.originWorldM = m_match.match.scenario.kites[h.kite].handM - flyer;
    def.realtimePriority = m_options.realtimePriority > 0 ? m_options.realtimePriority + 1 : 0;
    h.servo = std::make_unique<haptics::ServoLoop>(*h.device, *h.exchange, servoDefFor(*h.device, def));
    links.push_back(HandLink{h.kite, h.exchange.get()});
  }
  m_pilotLabels.assign(m_match.match.kites.size(), "");
  for (std::size_t i = 0; i < m_match.match.kites.size(); ++i) {
    char text[48];
    std::snprintf(text, sizeof text, "AI %.1f", m_match.match.kites[i].pilot.difficulty);
    m_pilotLabels[i] = text;
  }
  for (const Human& h : m_humans) m_pilotLabels[h.kite] = "player " + std::to_string(h.player) + " - " + h.device->name();
  m_focusKite = m_humans.empty() ? 0 : m_humans.front().kite;
  if (m_humans.empty()) warn("every kite is flown by an AI pilot: --players 1 to fly " + m_match.match.kites[0].name + " yourself");
  m_sim = std::make_unique<SimRunner>(Simulation(std::move(*match)), std::move(links));
  m_sim->latest(m_cur);
  m_sim->latestMatch(m_matchState);
  m_prev = m_cur;
  m_view = m_cur;
  m_eventsAnnounced = 0;
  m_matchCamera.reset();
  m_menu.camera = static_cast<int>(m_cameraMode);
  return Status::success();
}

bool Game::resultsShown() const { return m_matchState.finished && m_matchState.timeS - m_matchState.finishTimeS >= kResultsDelayS; }

Status Game::replayMatch() {
  if (!m_matchMode) return makeError("", "match", "not playing a match");
  auto match = buildMatch();
  if (!match) return match.error();
  m_sim->replace(Simulation(std::move(*match)));
  m_eventsAnnounced = 0;
  m_matchCamera.reset();
  return Status::success();
}

void Game::checkHumanDevices() {
  // A person's device that disappears mid-match: their kite holds its line where it was
  // (a match's pilots are fixed when it starts); the others play on.
  for (Human& h : m_humans) {
    if (h.device == &m_mouse || h.device == nullptr || h.lost) continue;
    if (h.device->connected()) h.seenConnected = true;
    else if (h.seenConnected) {
      h.lost = true;
      warn("player " + std::to_string(h.player) + "'s " + h.device->name() + " disconnected: " + m_match.match.kites[h.kite].name +
           " holds its line (R restarts the match)");
    }
  }
  // The timings view's haptic rate: player 1's servo loop.
  const double now = nowS();
  if (!m_humans.empty() && m_humans.front().servo && now - m_lastServoSampleS >= 1.0) {
    const std::uint64_t ticks = m_humans.front().servo->stats().ticks;
    if (m_lastServoSampleS > 0.0) m_hapticHz = static_cast<double>(ticks - m_lastServoTicks) / (now - m_lastServoSampleS);
    m_lastServoTicks = ticks;
    m_lastServoSampleS = now;
  }
}

std::string Game::deviceName() const { return m_device ? m_device->name() : "none"; }

Status Game::useDevice(const std::string& name) {
  std::unique_ptr<haptics::Device> next;
  if (name == "controller") next = std::make_unique<haptics::ControllerDevice>();
  else if (name == "osc") {
    haptics::OscDeviceDef def;
    def.port = static_cast<std::uint16_t>(m_options.oscPort);
    next = std::make_unique<haptics::OscDevice>(def);
  }
  const bool wasRunning = m_servo && m_servo->running();
  if (m_servo) m_servo->stop();
  m_servo.reset();
  if (m_otherDevice) m_otherDevice->close();
  m_otherDevice.reset();
  m_device = &m_mouse;
  m_deviceSeenConnected = false;
  Status result = Status::success();
  if (next) {
    if (auto s = next->open(); s.ok()) {
      m_otherDevice = std::move(next);
      m_device = m_otherDevice.get();
      if (name == "osc") std::fprintf(stderr, "tako-game: OSC device listening on 127.0.0.1:%u\n", static_cast<haptics::OscDevice*>(m_device)->port());
    } else {
      result = makeError("", "device", "the " + name + " device is not available (" + s.error().describe() + "): using the mouse");
    }
  }
  m_servo = std::make_unique<haptics::ServoLoop>(*m_device, m_exchange, servoDefFor(*m_device, m_servoDef));
  if (wasRunning || m_realtime) (void)m_servo->start();
  m_menu.device = indexIn(kDevices, m_device == &m_mouse ? "mouse" : name);
  return result;
}

void Game::checkDevice(double now) {
  // A device that disappears mid-flight (unplugged, the bridge quit): back to the mouse.
  // An OSC device is not connected until its bridge says hello, so only a device that
  // was seen connected can be lost.
  if (m_device != &m_mouse && m_device != nullptr && m_device->connected()) m_deviceSeenConnected = true;
  if (m_device != &m_mouse && m_device != nullptr && m_deviceSeenConnected && !m_device->connected()) {
    const std::string lost = m_device->name();
    (void)useDevice("mouse");
    warn("the " + lost + " device disconnected: the mouse has the line now");
  }
  if (m_servo && now - m_lastServoSampleS >= 1.0) {
    const std::uint64_t ticks = m_servo->stats().ticks;
    if (m_lastServoSampleS > 0.0) m_hapticHz = static_cast<double>(ticks - m_lastServoTicks) / (now - m_lastServoSampleS);
    m_lastServoTicks = ticks;
    m_lastServoSampleS = now;
  }
}

void Game::handleEvents(bool& quit) {
  SDL_Event e;
  while (SDL_PollEvent(&e) != 0) {
    if (e.type == SDL_QUIT) quit = true;
    if (m_ui && m_ui->processEvent(e)) continue;
    switch (e.type) {
      case SDL_MOUSEBUTTONDOWN:
      case SDL_MOUSEBUTTONUP: {
        const bool down = e.type == SDL_MOUSEBUTTONDOWN;
        if (e.button.button == SDL_BUTTON_LEFT) m_mouse.dragButton(down);
        if (e.button.button == SDL_BUTTON_RIGHT) m_orbitDragging = down;
        break;
      }
      case SDL_MOUSEMOTION:
        m_mouse.mouseMotion(e.motion.xrel, e.motion.yrel);
        if (m_orbitDragging) {
          m_orbit.yawRad += 0.005 * e.motion.xrel;
          m_orbit.pitchRad = std::clamp(m_orbit.pitchRad + 0.005 * e.motion.yrel, -0.1, 1.5);
        }
        break;
      case SDL_MOUSEWHEEL:
        if (m_cameraMode == render::CameraMode::Orbit && (SDL_GetModState() & KMOD_SHIFT) != 0)
          m_orbit.distanceM = std::clamp((m_orbit.distanceM > 0.0 ? m_orbit.distanceM : 40.0) * std::pow(0.9, e.wheel.y), 3.0, 300.0);
        else
          m_mouse.mouseWheel(e.wheel.y);
        break;
      case SDL_KEYDOWN:
      case SDL_KEYUP: {
        const bool down = e.type == SDL_KEYDOWN;
        const SDL_Keycode k = e.key.keysym.sym;
        const Uint8* keys = SDL_GetKeyboardState(nullptr);
        m_mouse.reelKeys(keys[SDL_SCANCODE_W] != 0, keys[SDL_SCANCODE_S] != 0);
        if (k == SDLK_SPACE) m_mouse.clutchKey(down);
        if (k == SDLK_e) m_mouse.primaryKey(down);
        if (!down || e.key.repeat != 0) break;
        if (k == SDLK_ESCAPE) quit = true;
        if (k == SDLK_p) {
          m_menu.paused = !m_menu.paused;
          m_sim->setPaused(m_menu.paused);
        }
        if (k == SDLK_n) m_sim->requestSingleStep();
        if (k == SDLK_r) {
          if (m_matchMode) {
            if (auto s = replayMatch(); !s.ok()) warn(s.error().describe());
          } else if (auto w = sim::World::create(m_flight.def); w) {
            m_sim->replaceWorld(std::move(*w));
          }
        }
        if (k == SDLK_q && m_matchMode) quit = true;
        if (k == SDLK_c) m_cameraMode = static_cast<render::CameraMode>((static_cast<int>(m_cameraMode) + 1) % kCameraCount);
        if (k >= SDLK_1 && k <= SDLK_7) {
          const auto i = static_cast<std::size_t>(k - SDLK_1);
          *m_overlays.flag(i) = !*m_overlays.flag(i);
        }
        break;
      }
      default: break;
    }
  }
}

void Game::frame(double now, bool lockstep) {
  // The two newest snapshots, and how far between them this frame is.
  m_sim->setSnapshotOptions(m_overlays.needsElements(), m_overlays.needsWind());
  if (m_sim->latest(m_fresh)) {
    std::swap(m_prev, m_cur);
    std::swap(m_cur, m_fresh);
    m_curArrivalS = now;
  }
  if (m_matchMode && m_sim->latestMatch(m_matchState)) {
    // Each new event is announced at the top of the screen as well as in the log.
    if (m_matchState.events.size() < m_eventsAnnounced) m_eventsAnnounced = 0;
    std::vector<std::string> names;
    for (const auto& k : m_match.match.kites) names.push_back(k.name);
    for (; m_eventsAnnounced < m_matchState.events.size(); ++m_eventsAnnounced) {
      const std::string text = describeEvent(m_matchState.events[m_eventsAnnounced], names);
      std::fprintf(stderr, "tako-game: %s\n", text.c_str());
      if (m_ui) m_ui->notify(text, now);
    }
  }
  if (m_cur.wind) m_lastWind = m_cur.wind;
  const double span = std::max(m_cur.timeS - m_prev.timeS, 1e-6);
  const double alpha = lockstep ? 1.0 : (now - m_curArrivalS) / span;
  render::interpolateSnapshots(m_prev, m_cur, alpha, m_view);
  if (!m_view.wind) m_view.wind = m_lastWind;

  const DebugFrame* debugFrame = nullptr;
  if (m_overlays.anyEnabled() && buildOverlays(m_overlays, m_view, m_overlayContext, m_debugQueue) > 0) {
    m_debugQueue.publish();
    m_debugFrame = m_debugQueue.published();
    debugFrame = &m_debugFrame;
  }
  int w = 0, h = 0;
  m_window->drawableSize(w, h);
  if (!lockstep && w > 0 && h > 0) m_renderer->resize(scaled(w), scaled(h));
  if (m_cameraMode == render::CameraMode::Match) {
    const double aspect = static_cast<double>(m_renderer->widthPx()) / std::max(1, m_renderer->heightPx());
    const double dt = lockstep ? kFrameDtS : std::clamp(now - m_lastFrameS, 0.0, 0.25);
    m_camera = m_matchCamera.update(m_view, aspect, dt);
  } else {
    m_camera = render::makeCamera(m_cameraMode, m_view, m_focusKite, m_orbit);
  }
  m_renderer->render(m_view, m_camera, debugFrame);

  if (m_matchMode) {
    m_matchHud = makeMatchHud(m_matchState, m_match.match, m_pilotLabels, &m_view);
    const SimStats st = m_sim->stats();
    if (st.paused) m_matchHud.status = "paused (P to resume, N to step)";
    else if (st.status != sim::RunStatus::Ok) m_matchHud.status = std::string("simulation stopped: ") + sim::runStatusName(st.status) + " (R to restart)";
    else if (m_matchState.finished) m_matchHud.status = "R replay   Q quit";
    else m_matchHud.status = "P pause  N step  R restart  C camera  Esc quit";
    m_results = resultsShown() ? makeResults(m_matchState, m_match.match) : debug::MatchResultsData{};
  }
  // Plots follow the kite in hand.
  if (!m_view.kites.empty()) {
    const sim::KiteSample& s = m_view.kites[0].sample;
    m_tension.add(s.tensionAtHandN);
    const double ground = m_flight.def.terrain.empty() ? 0.0 : m_flight.def.terrain.heightAt(s.kitePositionM.x(), s.kitePositionM.z());
    m_altitude.add(s.kitePositionM.y() - ground);
    m_alpha.add(s.angleOfAttackDeg);
  }
  // At full scale the UI is drawn into the frame itself (so captures include the HUD);
  // scaled down, the 3D frame is stretched to the window first and the UI drawn sharp on top.
  const bool scaledDown = m_options.renderScale < 1.0 && !lockstep;
  if (scaledDown) m_renderer->present(w, h);
  if (m_ui) {
    if (!scaledDown) m_renderer->bindOutput();
    m_ui->beginFrame();
    if (m_matchMode) {
      matchUi();
    } else if (!m_view.kites.empty()) {
      const sim::KiteView& k = m_view.kites[0];
      const sim::KiteSample& s = k.sample;
      debug::HudData hud;
      hud.kiteName = k.name;
      hud.tensionN = s.tensionAtHandN;
      hud.lineOutM = s.lineOutM;
      hud.altitudeM = m_altitude.latest();
      hud.windSpeedMps = s.windAtKiteMps.norm();
      hud.windDirectionDeg = radToDeg(std::atan2(s.windAtKiteMps.z(), s.windAtKiteMps.x()));
      hud.elevationDeg = sim::elevationDeg(s);
      hud.angleOfAttackDeg = s.angleOfAttackDeg;
      hud.simTimeS = m_view.timeS;
      hud.device = deviceName();
      const SimStats st = m_sim->stats();
      if (st.paused) hud.status = "paused (P to resume, N to step)";
      else if (st.status != sim::RunStatus::Ok) hud.status = std::string("simulation stopped: ") + sim::runStatusName(st.status) + " (R to relaunch)";
      else if (s.state != sim::KiteState::Flying) hud.status = std::string("kite ") + sim::kiteStateName(s.state) + " (R to relaunch)";
      m_ui->hud(hud);
    }
    m_ui->overlayPanel(m_overlays, m_overlayContext);
    m_menu.camera = static_cast<int>(m_cameraMode);
    const debug::MenuActions actions = m_matchMode ? m_ui->matchMenu(m_menu, kCameras) : m_ui->menu(m_menu, contentNames("kites", true), contentNames("environments", false), kDevices, kCameras);
    if (actions.cameraChanged) m_cameraMode = static_cast<render::CameraMode>(m_menu.camera);
    if (actions.pauseChanged) m_sim->setPaused(m_menu.paused);
    if (actions.step) m_sim->requestSingleStep();
    if (actions.deviceChanged)
      if (auto s = useDevice(kDevices[static_cast<std::size_t>(m_menu.device)]); !s.ok()) warn(s.error().describe());
    if (actions.reset) {
      if (m_matchMode) {
        if (auto s = replayMatch(); !s.ok()) warn(s.error().describe());
      } else if (auto w2 = sim::World::create(m_flight.def); w2) {
        m_sim->replaceWorld(std::move(*w2));
      }
    }
    if (actions.apply) {
      GameOptions next = m_options;
      const auto kites = contentNames("kites", true);
      const auto envs = contentNames("environments", false);
      if (!kites.empty()) next.kites = {kites[static_cast<std::size_t>(std::clamp(m_menu.kite, 0, static_cast<int>(kites.size()) - 1))]};
      if (!envs.empty()) next.environment = envs[static_cast<std::size_t>(std::clamp(m_menu.environment, 0, static_cast<int>(envs.size()) - 1))];
      next.windSpeedMps = m_menu.windSpeedMps;
      next.windDirectionDeg = m_menu.windDirectionDeg;
      next.scenario.clear();
      if (auto s = startFlight(next); s.ok()) m_options = next;
      else warn("could not start that flight: " + s.error().describe());
    }
    if (m_overlays.enabled("plots")) m_ui->plots(m_tension, m_altitude, m_alpha);
    if (m_overlays.enabled("curves") && !m_view.kites.empty() && !m_curves.empty()) {
      const sim::KiteView& k = m_view.kites[0];
      // The operating point: the element-weighted mean of the kite's cells.
      double cl = 0.0, cd = 0.0, weight = 0.0;
      for (const auto& e : k.elements) {
        cl += e.forceWeight * e.cl;
        cd += e.forceWeight * e.cd;
        weight += e.forceWeight;
      }
      if (weight > 0.0) {
        cl /= weight;
        cd /= weight;
      }
      m_ui->curves(m_curves[0], k.sample.angleOfAttackDeg, cl, cd);
    }
    if (m_overlays.enabled("timings")) {
      const SimStats st = m_sim->stats();
      m_ui->timings({st.stepUs, m_frameMs, m_hapticHz, st.steps, st.doubled, st.dropped});
    }
    // With the element view on, its α/CL/CD labels replace aero's α-only ones at the same points.
    if (debugFrame != nullptr)
      m_ui->labels(*debugFrame, [this](const Vec3& p) { return m_renderer->project(p); }, m_overlays.enabled("elements") ? "aero.alpha" : nullptr);
    m_ui->endFrame(now);
  }
  if (!lockstep) {
    if (!scaledDown) m_renderer->present(w, h);
    m_window->swap();
  }
  ++m_frames;
  const double ms = (now - m_lastFrameS) * 1000.0;
  if (m_lastFrameS > 0.0) m_frameMs = m_frameMs > 0.0 ? 0.95 * m_frameMs + 0.05 * ms : ms;
  m_lastFrameS = now;
}

void Game::matchUi() {
  m_ui->matchHud(m_matchHud);
  if (!resultsShown()) return;
  const debug::MatchResultsActions a = m_ui->matchResults(m_results);
  if (a.replay)
    if (auto s = replayMatch(); !s.ok()) warn(s.error().describe());
  if (a.quit) m_quitRequested = true;
}

void Game::runLockstep(int frames) {
  const int perFrame = std::max(1, static_cast<int>(std::lround(kFrameDtS / m_sim->dtS())));
  for (int f = 0; f < frames; ++f) {
    // The servo loop ticks once per frame on this thread (no servo thread in lockstep).
    if (m_servo && !m_servo->running()) m_servo->tick(m_sim->stats().simTimeS);
    for (Human& h : m_humans)
      if (h.servo && !h.servo->running()) h.servo->tick(m_sim->stats().simTimeS);
    m_sim->setSnapshotOptions(m_overlays.needsElements(), m_overlays.needsWind());
    m_sim->advance(perFrame);
    if (m_matchMode) checkHumanDevices();
    else checkDevice(nowS());
    frame(nowS(), true);
  }
}

void Game::advanceSimulation(double seconds) { m_sim->advance(static_cast<int>(std::lround(seconds / m_sim->dtS()))); }

void Game::drawFrame() {
  frame(nowS(), true);
  m_renderer->finish();
}

PlayStats Game::runRealtime(double seconds) {
  m_realtime = true;
  // At full scale the frame is drawn straight into the window: copying it there was a
  // full-screen pass on llvmpipe. Scaled down it is stretched to the window (present()).
  m_renderer->drawToWindow(m_options.renderScale >= 1.0);
  if (m_servo) (void)m_servo->start();
  for (Human& h : m_humans)
    if (auto s = h.servo->start(); !s.ok()) warn("player " + std::to_string(h.player) + "'s servo loop: " + s.error().describe());
  const SimStats before = m_sim->stats();
  // Real-time priority for the simulation (above) and the servo loop (set in its def)
  // when the system grants it; both fall back to normal scheduling.
  m_sim->start(m_options.realtimePriority);
  const double start = nowS();
  const std::uint64_t framesBefore = m_frames;
  double frameSum = 0.0;
  bool quit = false;
  double last = start;
  while (!quit && !m_quitRequested && nowS() - start < seconds) {
    handleEvents(quit);
    const double now = nowS();
    if (m_matchMode) checkHumanDevices();
    else checkDevice(now);
    frame(now, false);
    const double after = nowS();
    frameSum += after - now;
    // Headless there is no vsync: hold the display rate (60 Hz) by sleeping out the frame.
    if (m_options.headlessS > 0.0) {
      const double next = last + kFrameDtS;
      if (after < next) std::this_thread::sleep_for(std::chrono::duration<double>(next - after));
      last = std::max(next, after);
    }
  }
  const double wall = nowS() - start;
  m_renderer->drawToWindow(false);
  m_sim->stop();
  if (m_servo) m_servo->stop();
  for (Human& h : m_humans) h.servo->stop();
  const SimStats st = m_sim->stats();
  PlayStats p;
  p.wallS = wall;
  p.frames = m_frames - framesBefore;
  p.meanFrameMs = p.frames > 0 ? 1000.0 * frameSum / static_cast<double>(p.frames) : 0.0;
  p.simSteps = st.steps - before.steps;
  p.expectedSteps = static_cast<std::uint64_t>(std::floor(wall / m_sim->dtS()));
  p.doubledSteps = st.doubled;
  p.droppedSteps = st.dropped;
  p.simUsPerStep = st.stepUs;
  p.hapticHz = m_hapticHz;
  p.glErrors = m_renderer->glErrorCount();
  p.simRealtime = st.realtime;
  return p;
}

int Game::run() {
  if (!m_options.screenshot.empty()) {
    // The kite climbs first, as fast as the machine can step, then the frames are drawn.
    advanceSimulation(m_options.warmupS);
    runLockstep(m_options.frames);
    const render::Image image = capture();
    if (auto s = render::writePng(m_options.screenshot, image); !s.ok()) {
      std::fprintf(stderr, "tako-game: %s\n", s.error().describe().c_str());
      return 1;
    }
    std::fprintf(stderr, "tako-game: wrote %s (%dx%d, %d frames after %.1f s of flight, %llu GL errors)\n", m_options.screenshot.c_str(),
                 image.width, image.height, m_options.frames, m_options.warmupS, static_cast<unsigned long long>(m_renderer->glErrorCount()));
    return m_renderer->glErrorCount() == 0 ? 0 : 1;
  }
  if (m_options.headlessS > 0.0) {
    const PlayStats p = runRealtime(m_options.headlessS);
    char json[768];
    std::snprintf(json, sizeof json,
                  "{\"wall_s\": %.3f, \"frames\": %llu, \"mean_frame_ms\": %.3f, \"sim_steps\": %llu, \"expected_steps\": %llu, "
                  "\"doubled_steps\": %llu, \"dropped_steps\": %llu, \"sim_us_per_step\": %.2f, \"haptic_hz\": %.1f, \"gl_errors\": %llu, "
                  "\"sim_realtime\": %s}\n",
                  p.wallS, static_cast<unsigned long long>(p.frames), p.meanFrameMs, static_cast<unsigned long long>(p.simSteps),
                  static_cast<unsigned long long>(p.expectedSteps), static_cast<unsigned long long>(p.doubledSteps),
                  static_cast<unsigned long long>(p.droppedSteps), p.simUsPerStep, p.hapticHz, static_cast<unsigned long long>(p.glErrors), p.simRealtime ? "true" : "false");
    std::fputs(json, stdout);
    if (!m_options.statsJson.empty()) {
      std::ofstream out(m_options.statsJson);
      out << json;
    }
    return 0;
  }
  runRealtime(1.0e12);
  return 0;
}

}  // namespace tako::game
