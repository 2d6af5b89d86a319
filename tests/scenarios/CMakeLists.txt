# Physics scenario tests: the shipped scenarios flown for real, with bounds derived
# from the physics (each test says where its bound comes from).
tako_add_test(scenarios
  SOURCES FlightTest.cpp QuasiStatic.cpp MatchTest.cpp
  LIBS tako::assets tako::sim)
