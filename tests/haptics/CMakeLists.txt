tako_add_test(haptics
  SOURCES ExchangeTest.cpp MappingTest.cpp SafetyTest.cpp ServoLoopTest.cpp
  LIBS tako::haptics)
