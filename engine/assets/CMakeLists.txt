# assets: reading content files into the other modules' definitions — name
# resolution under content/, images (stb) and, later, meshes (assimp).
file(GLOB TAKO_ASSETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tako_add_module(assets
  SOURCES ${TAKO_ASSETS_SOURCES}
  MODULES core fluid
  PRIVATE_LIBS PkgConfig::STB)
