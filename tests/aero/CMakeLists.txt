tako_add_test(aero
  SOURCES CoefficientsTest.cpp CsvTest.cpp KiteDefTest.cpp KiteAeroTest.cpp TrimTest.cpp FrameDeflectionTest.cpp
          FlightStabilityTest.cpp
  LIBS tako::aero)
