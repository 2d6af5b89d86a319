# tako-bench-haptics: a plain program (it measures 10 s real-time runs, which
# Google Benchmark's repetition model does not fit). `./tako bench haptics` runs it
# with --benchmark_out=FILE; it writes its JSON there and prints it. Not a CTest test.
tako_add_tool(tako-bench-haptics SOURCES main.cpp LIBS tako::haptics tako_haptic_sim)
