tako_add_test(assets
  SOURCES EnvironmentLoaderTest.cpp ImageTest.cpp
  LIBS tako::assets)
# Mesh import, outline rectangles and imported flight (issue 8).
target_sources(tako_assets_tests PRIVATE MeshFiles.cpp KiteImportTest.cpp OutlineTest.cpp ImportedFlightTest.cpp KiteMeshTest.cpp FbxImportTest.cpp)
target_link_libraries(tako_assets_tests PRIVATE assimp::assimp)
