tako_add_benchmark(tako-bench-render SOURCES RenderBench.cpp LIBS tako_game_lib)
