tako_add_test(physics
  SOURCES RopeDragTest.cpp ExtensionLimitTest.cpp PhysicsWorldTest.cpp RopeSoftBodySolverTest.cpp
    StringContactTest.cpp CutTest.cpp RobustnessTest.cpp
  LIBS tako::physics PkgConfig::BULLET)
# The rope solver test drives the module's private Bullet solver directly.
target_include_directories(tako_physics_tests PRIVATE ${PROJECT_SOURCE_DIR}/engine/physics/src)
