#pragma once
/// render: the SDL window and OpenGL 3.3 core context; sky, terrain, the flyer, kites
/// (deforming painted sail or imported mesh), strings and tails, shadows and the
/// debug-draw lines, with interpolation between simulation snapshots.
/// It must not know the live World: everything it draws comes from sim::WorldSnapshot
/// (and core's DebugFrame); it knows no input devices and no ImGui.

#include "tako/render/Camera.h"
#include "tako/render/Image.h"
#include "tako/render/Interpolate.h"
#include "tako/render/KitePaint.h"
#include "tako/render/MeshData.h"
#include "tako/render/Renderer.h"
#include "tako/render/Window.h"
