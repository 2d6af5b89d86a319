# debug: the overlays — 3D geometry built from snapshots into core's debug-draw
# queue (forces, the element rectangles, the wind, the solid terrain cells) and the
# Dear ImGui panels (toggles, HUD, plots, coefficient curves, timings, labels).
# Dear ImGui stays inside this module.
tako_add_module(debug
  SOURCES
    src/Overlays.cpp
    src/DebugUi.cpp
  MODULES core aero fluid sim render
  PRIVATE_LIBS PkgConfig::IMGUI SDL2::SDL2 ${CMAKE_DL_LIBS})
