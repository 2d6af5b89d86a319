# fluid: the wind — a 3D stable-fluids grid on a staggered (MAC) mesh, terrain as
# solid cells, log-law inflow with seeded gusts, sampling anywhere. Uses core only.
tako_add_module(fluid
  SOURCES
    src/EnvironmentDef.cpp
    src/Gusts.cpp
    src/MacVelocity.cpp
    src/PressureSolver.cpp
    src/ProjectPasses.cpp
    src/WindField.cpp
  MODULES core)
