#pragma once
// A virtual game controller through SDL's own virtual joystick driver (SDL 2.24+,
// ../shared/docs/STACK.md), for tests that plug a controller in and pull it out.

#include <SDL2/SDL.h>

namespace tako::test {

/// The description of a virtual game controller with every axis and button, for a test
/// to add to (a name, a rumble callback) before attaching it.
inline SDL_VirtualJoystickDesc virtualGameControllerDesc() {
  SDL_VirtualJoystickDesc desc;
  SDL_zero(desc);
  desc.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  desc.type = SDL_JOYSTICK_TYPE_GAMECONTROLLER;
  desc.naxes = SDL_CONTROLLER_AXIS_MAX;
  desc.nbuttons = SDL_CONTROLLER_BUTTON_MAX;
  return desc;
}

/// Attaches a virtual game controller with every axis and button; its device index, or
/// −1 (SDL_GetError() says why).
inline int attachVirtualGameController() {
  SDL_VirtualJoystickDesc desc = virtualGameControllerDesc();
  return SDL_JoystickAttachVirtualEx(&desc);
}

}  // namespace tako::test
