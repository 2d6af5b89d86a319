tako_add_benchmark(tako-bench-physics SOURCES PhysicsBench.cpp LIBS tako::physics)
