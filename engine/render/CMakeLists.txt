# render: the SDL window and its OpenGL 3.3 core context; sky, terrain, the flyer,
# kites (deforming sail or an imported mesh), strings and tails, shadows and the
# debug-draw lines. Reads simulation state only through sim::WorldSnapshot.
# SDL2 (window) and OpenGL stay inside this module; stb writes the screenshots.
tako_add_module(render
  SOURCES
    src/Image.cpp
    src/KitePaint.cpp
    src/MeshData.cpp
    src/Camera.cpp
    src/Interpolate.cpp
    src/Window.cpp
    src/Renderer.cpp
    src/GlUtil.cpp
  MODULES core sim
  PRIVATE_LIBS SDL2::SDL2 OpenGL::OpenGL PkgConfig::STB)
