# tako-design (./tako design): a kite's flight over a range of winds and a sweep of one
# design parameter. The analysis is a library so tests/regress can check it directly.
add_library(tako_design_analysis STATIC Analysis.cpp)
target_include_directories(tako_design_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tako_design_analysis PUBLIC tako::aero)
tako_set_flags(tako_design_analysis)

tako_add_tool(tako-design SOURCES main.cpp LIBS tako_design_analysis tako_regress_support tako::assets tako::sim)
