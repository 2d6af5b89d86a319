#include "tako/render/Window.h"

#include "Gl.h"

#include <SDL2/SDL.h>

#include <cstdlib>
#include <cstring>

namespace tako::render {

Result<std::unique_ptr<Window>> Window::create(const WindowDef& def) {
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0)
    return makeError("", "video", std::string("SDL could not start its video: ") + SDL_GetError() +
                                      " (no display? run with SDL_VIDEODRIVER=offscreen for headless rendering)");
  // OpenGL 3.3 core with a debug context, so errors reach the renderer's callback.
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_FLAGS, SDL_GL_CONTEXT_DEBUG_FLAG);
  SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
  SDL_GL_SetAttribute(SDL_GL_DEPTH_SIZE, 24);
  Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_ALLOW_HIGHDPI;
  if (def.hidden) flags |= SDL_WINDOW_HIDDEN;
  if (def.resizable) flags |= SDL_WINDOW_RESIZABLE;
  std::unique_ptr<Window> window(new Window());
  window->m_window = SDL_CreateWindow(def.title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, def.widthPx, def.heightPx, flags);
  if (window->m_window == nullptr) {
    std::string why = SDL_GetError();
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    return makeError("", "window", "SDL could not open a window: " + why);
  }
  window->m_context = SDL_GL_CreateContext(window->m_window);
  if (window->m_context == nullptr)
    return makeError("", "opengl", std::string("no OpenGL 3.3 core context: ") + SDL_GetError());
  SDL_GL_MakeCurrent(window->m_window, window->m_context);
  SDL_GL_SetSwapInterval(def.vsync ? 1 : 0);
  return window;
}

Window::~Window() {
  if (m_context != nullptr) SDL_GL_DeleteContext(m_context);
  if (m_window != nullptr) SDL_DestroyWindow(m_window);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

void Window::swap() { SDL_GL_SwapWindow(m_window); }

void Window::drawableSize(int& widthPx, int& heightPx) const { SDL_GL_GetDrawableSize(m_window, &widthPx, &heightPx); }

std::string Window::videoDriver() const {
  const char* name = SDL_GetCurrentVideoDriver();
  return name ? name : "";
}

std::string Window::glDescription() const {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " on " + (renderer ? renderer : "?");
}

bool displayAvailable() {
  const char* driver = std::getenv("SDL_VIDEODRIVER");
  if (driver != nullptr && std::strcmp(driver, "offscreen") == 0) return true;
  const char* x = std::getenv("DISPLAY");
  const char* wl = std::getenv("WAYLAND_DISPLAY");
  return (x != nullptr && *x != '\0') || (wl != nullptr && *wl != '\0');
}

}  // namespace tako::render
