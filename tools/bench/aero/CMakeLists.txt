tako_add_benchmark(tako-bench-aero SOURCES AeroBench.cpp LIBS tako::aero)
