tako_add_test(fluid
  SOURCES EnvironmentDefTest.cpp WindFieldTest.cpp GustsTest.cpp StepPassesTest.cpp
  LIBS tako::fluid)
