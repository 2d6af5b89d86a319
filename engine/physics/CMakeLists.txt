# physics: the Bullet world (kite rigid bodies, strings and tails as soft-body ropes,
# extension limiting, tension sensors, reel, terrain). Bullet stays private to this
# module: no public header includes it.
tako_add_module(physics
  SOURCES
    src/ExtensionLimit.cpp
    src/RopeDrag.cpp
    src/PhysicsDefs.cpp
    src/PhysicsWorld.cpp
    src/RopeSoftBodySolver.cpp
    src/StringContact.cpp
  MODULES core
  PRIVATE_LIBS PkgConfig::BULLET)
