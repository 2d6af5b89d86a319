#pragma once
/// render/Window: an SDL2 window with an OpenGL 3.3 core context. Works on a desktop
/// and headless (SDL_VIDEODRIVER=offscreen gives a GL context on llvmpipe with no
/// display; docs/STACK.md). Owns SDL's video subsystem while it lives.

#include "tako/core/Result.h"

#include <memory>
#include <string>

struct SDL_Window;

namespace tako::render {

struct WindowDef {
  int widthPx = 1280;
  int heightPx = 720;
  std::string title = "Tako";
  bool hidden = false;      ///< no visible window (tests, screenshots)
  bool vsync = true;        ///< swap at the display's rate
  bool resizable = true;
};

class Window {
 public:
  /// Opens the window and makes its context current on this thread. The error says
  /// what failed (no display, no GL 3.3 core) and what to try.
  static Result<std::unique_ptr<Window>> create(const WindowDef& def);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  SDL_Window* sdlWindow() const { return m_window; }
  /// The SDL_GLContext (for Dear ImGui's backend).
  void* glContext() const { return m_context; }
  /// Shows the back buffer.
  void swap();
  /// The drawable size (px).
  void drawableSize(int& widthPx, int& heightPx) const;
  /// SDL's video driver ("x11", "wayland", "offscreen", …).
  std::string videoDriver() const;
  /// GL_VERSION and GL_RENDERER, for logs.
  std::string glDescription() const;

 private:
  Window() = default;
  SDL_Window* m_window = nullptr;
  void* m_context = nullptr;
};

/// True when a display can be used: SDL_VIDEODRIVER=offscreen is set, or DISPLAY or
/// WAYLAND_DISPLAY is.
bool displayAvailable();

}  // namespace tako::render
