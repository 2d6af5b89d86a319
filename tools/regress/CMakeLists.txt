# tako-regress (./tako regress) and the support library it shares with tako-design
# and the bench report: parallel child runs, traces, goldens, PNG plots.
add_library(tako_regress_text STATIC src/EasyFont.c)
# stb's single-file libraries are third-party C: built without our C++ warning set.
target_include_directories(tako_regress_text SYSTEM PRIVATE /usr/include)

add_library(tako_regress_support STATIC src/Support.cpp src/Golden.cpp)
target_include_directories(tako_regress_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tako_regress_support PUBLIC tako::core PRIVATE tako_regress_text)
target_compile_definitions(tako_regress_support PRIVATE TAKO_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
tako_set_flags(tako_regress_support)

tako_add_tool(tako-regress SOURCES main.cpp LIBS tako_regress_support tako::assets tako::sim)
# Matches run through tako-sim, so it is built with the regress tool.
add_dependencies(tako-regress tako-sim)

# Merges ./tako bench results and checks them against docs/bench/budget.json (not named
# tako-bench-*: ./tako bench runs every program with that prefix).
tako_add_tool(tako-budget SOURCES Budget.cpp LIBS tako_regress_support)
# GCC 12 with -fsanitize=address warns falsely inside libstdc++'s <regex>
# (-Wmaybe-uninitialized in std::function's move, GCC bug 105616); -Werror made the
# sanitizer build of this one file fail.
if(TAKO_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(Budget.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
