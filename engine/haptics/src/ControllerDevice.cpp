#include "tako/haptics/ControllerDevice.h"

#include <SDL.h>

#include <algorithm>
#include <cmath>

namespace tako::haptics {

ControllerDevice::ControllerDevice(const ControllerDef& def) : m_def(def) {}

ControllerDevice::~ControllerDevice() { close(); }

DeviceLimits ControllerDevice::limits() const {
  DeviceLimits l;
  l.workspaceRadiusM = m_def.workspaceRadiusM;
  l.maxForceN = m_def.maxForceN;
  l.stiffnessNpm = 1.0;  // nothing is rendered as a stiffness; a nominal value
  return l;
}

Status ControllerDevice::open() {
  close();
  if (!(m_def.fullStickSpeedMps > 0.0) || !(m_def.deadzone >= 0.0 && m_def.deadzone < 1.0) || !(m_def.workspaceRadiusM > 0.0) ||
      !(m_def.maxForceN > 0.0) || !(m_def.rumbleFullScaleN > 0.0) || !(m_def.rumbleRefreshS > 0.0) || !std::isfinite(m_def.maxReelRateMps)) {
    return makeError("", "controller", "expected positive speeds, limits and rumble settings, and a deadzone in [0, 1)");
  }
  // Controllers keep working while the window is in the background (or absent).
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) != 0) return makeError("", "", std::string("SDL game controllers: ") + SDL_GetError());
  m_sdlController = true;
  int index = m_def.joystickIndex;
  if (index < 0) {
    for (int i = 0; i < SDL_NumJoysticks(); ++i) {
      if (SDL_IsGameController(i)) {
        index = i;
        break;
      }
    }
  }
  if (index < 0 || index >= SDL_NumJoysticks() || !SDL_IsGameController(index)) {
    close();
    return makeError("", "", "no game controller is connected");
  }
  m_controller = SDL_GameControllerOpen(index);
  if (m_controller == nullptr) {
    const std::string why = SDL_GetError();
    close();
    return makeError("", "", "cannot open the game controller: " + why);
  }
  const char* name = SDL_GameControllerName(m_controller);
  m_name = std::string("controller(") + (name != nullptr ? name : "?") + ")";
  // Haptics are optional: most pads only rumble.
  if (SDL_InitSubSystem(SDL_INIT_HAPTIC) == 0) {
    m_sdlHaptic = true;
    m_haptic = SDL_HapticOpenFromJoystick(SDL_GameControllerGetJoystick(m_controller));
    if (m_haptic != nullptr && (SDL_HapticQuery(m_haptic) & SDL_HAPTIC_CONSTANT) != 0) {
      SDL_HapticEffect effect{};
      effect.type = SDL_HAPTIC_CONSTANT;
      effect.constant.direction.type = SDL_HAPTIC_CARTESIAN;
      effect.constant.length = SDL_HAPTIC_INFINITY;
      effect.constant.level = 0;
      m_effect = SDL_HapticNewEffect(m_haptic, &effect);
      if (m_effect >= 0 && SDL_HapticRunEffect(m_haptic, m_effect, 1) != 0) {
        SDL_HapticDestroyEffect(m_haptic, m_effect);
        m_effect = -1;
      }
    }
  }
  m_positionM.setZero();
  m_velocityMps.setZero();
  m_hasRead = false;
  m_connected = true;
  return Status::success();
}

void ControllerDevice::close() {
  if (m_haptic != nullptr) {
    if (m_effect >= 0) SDL_HapticDestroyEffect(m_haptic, m_effect);
    SDL_HapticClose(m_haptic);
  }
  m_haptic = nullptr;
  m_effect = -1;
  if (m_controller != nullptr) {
    SDL_GameControllerRumble(m_controller, 0, 0, 0);
    SDL_GameControllerClose(m_controller);
  }
  m_controller = nullptr;
  if (m_sdlHaptic) SDL_QuitSubSystem(SDL_INIT_HAPTIC);
  if (m_sdlController) SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  m_sdlHaptic = false;
  m_sdlController = false;
  m_connected = false;
}

double ControllerDevice::stick(int axis) const {
  // −1…1 with a rescaled deadzone, so motion starts smoothly at its edge.
  const double raw = std::clamp(SDL_GameControllerGetAxis(m_controller, static_cast<SDL_GameControllerAxis>(axis)) / 32767.0, -1.0, 1.0);
  const double magnitude = std::abs(raw);
  if (magnitude <= m_def.deadzone) return 0.0;
  return std::copysign((magnitude - m_def.deadzone) / (1.0 - m_def.deadzone), raw);
}

DeviceSample ControllerDevice::read(double nowS) {
  if (m_controller == nullptr) return {};
  // Poll the joystick state here: no event loop is needed on this thread.
  SDL_GameControllerUpdate();
  m_connected = SDL_GameControllerGetAttached(m_controller) == SDL_TRUE;
  if (!m_connected) return {};
  const double dtS = m_hasRead ? std::clamp(nowS - m_lastReadS, 0.0, 0.1) : 0.0;
  m_lastReadS = nowS;
  m_hasRead = true;

  // Rate control: sticks give a velocity; SDL's stick y is + downward, so pushing
  // the left stick forward (away from the user) is device −z and the right stick up is +y.
  m_velocityMps = m_def.fullStickSpeedMps *
                  Vec3(stick(SDL_CONTROLLER_AXIS_LEFTX), -stick(SDL_CONTROLLER_AXIS_RIGHTY), stick(SDL_CONTROLLER_AXIS_LEFTY));
  m_positionM += m_velocityMps * dtS;
  const double r = m_positionM.norm();
  if (r > m_def.workspaceRadiusM) m_positionM *= m_def.workspaceRadiusM / r;

  DeviceSample s;
  s.positionM = m_positionM;
  s.velocityMps = m_velocityMps;
  const double payOut = SDL_GameControllerGetAxis(m_controller, SDL_CONTROLLER_AXIS_TRIGGERRIGHT) / 32767.0;
  const double reelIn = SDL_GameControllerGetAxis(m_controller, SDL_CONTROLLER_AXIS_TRIGGERLEFT) / 32767.0;
  s.reelRateMps = m_def.maxReelRateMps * (std::clamp(payOut, 0.0, 1.0) - std::clamp(reelIn, 0.0, 1.0));
  if (SDL_GameControllerGetButton(m_controller, SDL_CONTROLLER_BUTTON_LEFTSHOULDER)) s.buttons |= kButtonClutch;
  if (SDL_GameControllerGetButton(m_controller, SDL_CONTROLLER_BUTTON_A)) s.buttons |= kButtonPrimary;
  if (SDL_GameControllerGetButton(m_controller, SDL_CONTROLLER_BUTTON_B)) s.buttons |= kButtonSecondary;
  // The right shoulder brings the device back to its centre (the clutch idea for rate control).
  if (SDL_GameControllerGetButton(m_controller, SDL_CONTROLLER_BUTTON_RIGHTSHOULDER)) m_positionM.setZero();
  s.valid = true;
  return s;
}

void ControllerDevice::writeForce(const Vec3& forceDeviceN, double nowS) {
  if (m_controller == nullptr || !m_connected) return;
  const double level = std::clamp(forceDeviceN.norm() / m_def.rumbleFullScaleN, 0.0, 1.0);
  // Rumble: only when it changes by more than 1/256 or before the last request runs
  // out, because each request is a USB/Bluetooth transfer on real pads.
  if (std::abs(level - m_rumbleLevel) > 1.0 / 256.0 || nowS - m_lastRumbleS >= m_def.rumbleRefreshS) {
    const auto low = static_cast<Uint16>(std::lround(level * 65535.0));
    const auto high = static_cast<Uint16>(std::lround(level * level * 65535.0));  // the fine buzz grows later
    SDL_GameControllerRumble(m_controller, low, high, static_cast<Uint32>(std::lround(2000.0 * m_def.rumbleRefreshS)));
    m_rumbleLevel = level;
    m_lastRumbleS = nowS;
  }
  // A constant-force effect, where the controller has one, at most every 10 ms.
  if (m_effect >= 0 && nowS - m_lastEffectS >= 0.01) {
    SDL_HapticEffect effect{};
    effect.type = SDL_HAPTIC_CONSTANT;
    effect.constant.direction.type = SDL_HAPTIC_CARTESIAN;
    // SDL's cartesian direction (SDL_haptic.h) is where the force comes *from*, with
    // x east (right), y south (toward the user), z up: so it is −F in (x, z, y) order.
    const double n = forceDeviceN.norm();
    const Vec3 d = n > 0.0 ? Vec3(forceDeviceN / n) : Vec3::Zero();
    effect.constant.direction.dir[0] = static_cast<Sint32>(std::lround(-d.x() * 10000.0));
    effect.constant.direction.dir[1] = static_cast<Sint32>(std::lround(-d.z() * 10000.0));
    effect.constant.direction.dir[2] = static_cast<Sint32>(std::lround(-d.y() * 10000.0));
    effect.constant.length = SDL_HAPTIC_INFINITY;
    effect.constant.level = static_cast<Sint16>(std::lround(level * 32767.0));
    SDL_HapticUpdateEffect(m_haptic, m_effect, &effect);
    m_lastEffectS = nowS;
  }
}

}  // namespace tako::haptics
