tako_add_test(assets
  SOURCES EnvironmentLoaderTest.cpp
  LIBS tako::assets)
