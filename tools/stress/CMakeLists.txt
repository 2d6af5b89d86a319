# tako-stress: the seeded stress matrix behind `./tako stress` (docs/robustness.md).
tako_add_tool(tako-stress SOURCES main.cpp StressCase.cpp LongRun.cpp LIBS tako::assets tako::sim)
target_include_directories(tako-stress PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
