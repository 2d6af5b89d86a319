tako_add_test(haptics
  SOURCES ExchangeTest.cpp MappingTest.cpp SafetyTest.cpp ServoLoopTest.cpp OscTest.cpp ReplayTest.cpp
  LIBS tako::haptics tako_haptic_sim)
