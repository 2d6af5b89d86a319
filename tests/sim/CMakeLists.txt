tako_add_test(sim
  SOURCES ScenarioTest.cpp ControlTest.cpp FlightStatsTest.cpp WorldTest.cpp MatchParseTest.cpp
  LIBS tako::sim)
