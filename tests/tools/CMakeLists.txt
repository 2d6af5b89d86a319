# Tests of the command-line programs, run as a user runs them.
tako_add_test(tools SOURCES SimToolTest.cpp LIBS tako::core)
target_compile_definitions(tako_tools_tests PRIVATE TAKO_SIM_EXE="$<TARGET_FILE:tako-sim>")
add_dependencies(tako_tools_tests tako-sim)
