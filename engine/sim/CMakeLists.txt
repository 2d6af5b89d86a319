# sim: the world that runs one fixed step (wind → aero → physics → constraints),
# scenario definitions, run statistics, and the determinism hash.
tako_add_module(sim
  SOURCES
    src/Scenario.cpp
    src/FlightStats.cpp
    src/World.cpp
    src/Runner.cpp
    src/Pilot.cpp
    src/Match.cpp
  MODULES core aero fluid physics)
