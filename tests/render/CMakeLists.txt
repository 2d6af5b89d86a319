tako_add_test(render
  SOURCES MeshDataTest.cpp KitePaintTest.cpp InterpolateTest.cpp CameraTest.cpp RenderPixelsTest.cpp
  LIBS tako::render tako::assets
  # Headless GL on llvmpipe, no display needed (docs/STACK.md).
  ENVIRONMENT SDL_VIDEODRIVER=offscreen SDL_AUDIODRIVER=dummy)
