tako_add_benchmark(tako-bench-fluid
  SOURCES FluidBench.cpp StamReference.cpp
  LIBS tako::fluid)
