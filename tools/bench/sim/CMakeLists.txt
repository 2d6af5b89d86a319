tako_add_benchmark(tako-bench-sim SOURCES SimBench.cpp LIBS tako::assets tako::sim)
