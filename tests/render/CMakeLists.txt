tako_add_test(render
  SOURCES MeshDataTest.cpp KitePaintTest.cpp InterpolateTest.cpp CameraTest.cpp RenderPixelsTest.cpp
  LIBS tako::render tako::assets)
