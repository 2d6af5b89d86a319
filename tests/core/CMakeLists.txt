tako_add_test(core
  SOURCES ResultTest.cpp JsonTest.cpp RngTest.cpp StateHashTest.cpp ClockTest.cpp ProfileTest.cpp DebugDrawTest.cpp HeightfieldTest.cpp
  LIBS tako::core)
