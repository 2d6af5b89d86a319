tako_add_benchmark(tako-bench-sim SOURCES SimBench.cpp MatchBench.cpp LIBS tako::assets tako::sim)
