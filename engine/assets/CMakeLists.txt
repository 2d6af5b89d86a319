# assets: reading content files into the other modules' definitions — name
# resolution under content/, images (stb) and, later, meshes (assimp).
file(GLOB TAKO_ASSETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
tako_add_module(assets
  SOURCES ${TAKO_ASSETS_SOURCES}
  MODULES core aero fluid physics sim
  PRIVATE_LIBS PkgConfig::STB)
# Mesh import (issue 8): assimp reads every mesh format and writes the kites' .glb.
target_link_libraries(tako_assets PRIVATE assimp::assimp)
