tako_add_test(fluid
  SOURCES EnvironmentDefTest.cpp WindFieldTest.cpp GustsTest.cpp StepPassesTest.cpp PreconditionerTest.cpp
    AdvectionKernelTest.cpp
  LIBS tako::fluid)
