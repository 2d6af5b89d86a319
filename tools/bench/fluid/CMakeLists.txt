tako_add_benchmark(tako-bench-fluid
  SOURCES FluidBench.cpp StamReference.cpp PressureBench.cpp
  LIBS tako::fluid)
