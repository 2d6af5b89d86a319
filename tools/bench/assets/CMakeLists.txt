tako_add_benchmark(tako-bench-assets SOURCES AssetsBench.cpp LIBS tako::assets)
