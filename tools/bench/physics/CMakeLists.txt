tako_add_benchmark(tako-bench-physics SOURCES PhysicsBench.cpp LIBS tako::physics)
# String–string contact's cost against the number of kites (docs/kenka.md).
tako_add_benchmark(tako-bench-contact SOURCES ContactBench.cpp LIBS tako::physics)
