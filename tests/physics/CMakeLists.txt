tako_add_test(physics
  SOURCES RopeDragTest.cpp ExtensionLimitTest.cpp PhysicsWorldTest.cpp
  LIBS tako::physics)
