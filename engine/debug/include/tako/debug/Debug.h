#pragma once
/// debug: the named overlays (3D geometry into core's debug-draw queue) and the Dear
/// ImGui panels (HUD, toggles, plots, coefficient curves, timings, labels). Zero cost
/// when off. It must not know the live World (snapshots only) nor draw GL itself
/// (the renderer draws its lines; ImGui's backend draws the panels).

#include "tako/debug/DebugUi.h"
#include "tako/debug/Overlays.h"
