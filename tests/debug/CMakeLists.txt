tako_add_test(debug
  SOURCES OverlaysTest.cpp DebugUiTest.cpp
  LIBS tako::debug tako::render tako::assets)
