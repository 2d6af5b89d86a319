# Helpers that keep every module, test and tool built the same way.

# Flags for our own code only (third-party headers come in as SYSTEM).
function(tako_set_flags target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    -Wformat=2 -Wimplicit-fallthrough
    # Reproducible floating point: no fused multiply-add contraction, no fast-math.
    -ffp-contract=off -fno-fast-math)
  if(TAKO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(TAKO_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(TAKO_TSAN)
    target_compile_options(${target} PRIVATE -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=thread)
  endif()
endfunction()

# tako_add_module(NAME SOURCES ... [MODULES core ...] [LIBS ...] [PRIVATE_LIBS ...])
# Creates tako_<NAME>. MODULES must come before NAME in TAKO_MODULE_ORDER.
function(tako_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;MODULES;LIBS;PRIVATE_LIBS" ${ARGN})
  list(FIND TAKO_MODULE_ORDER ${name} selfIndex)
  if(selfIndex EQUAL -1)
    message(FATAL_ERROR "tako_add_module: '${name}' is not in TAKO_MODULE_ORDER")
  endif()
  set(deps)
  foreach(dep IN LISTS ARG_MODULES)
    list(FIND TAKO_MODULE_ORDER ${dep} depIndex)
    if(depIndex EQUAL -1 OR NOT depIndex LESS selfIndex)
      message(FATAL_ERROR "tako_${name} may not use tako_${dep}: the module order is ${TAKO_MODULE_ORDER} (docs/DESIGN.md)")
    endif()
    list(APPEND deps tako_${dep})
  endforeach()
  add_library(tako_${name} STATIC ${ARG_SOURCES})
  add_library(tako::${name} ALIAS tako_${name})
  # Public headers are included as <tako/<module>/Header.h> via engine/<module>/include.
  target_include_directories(tako_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(tako_${name} PUBLIC ${deps} ${ARG_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  tako_set_flags(tako_${name})
endfunction()

# tako_add_test(MODULE SOURCES ... [LIBS ...] [ENVIRONMENT ...] [LABELS ...])
# One GoogleTest executable per module: tako_<MODULE>_tests, each test a CTest test.
function(tako_add_test module)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;ENVIRONMENT;LABELS" ${ARGN})
  set(exe tako_${module}_tests)
  add_executable(${exe} ${ARG_SOURCES})
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  # Under the sanitizers the GL driver stays loaded, so that LeakSanitizer can tell its
  # process-lifetime state from a leak (tests/support/GlDriverResident.cpp).
  if(TAKO_SANITIZE)
    target_sources(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/GlDriverResident.cpp)
    target_link_libraries(${exe} PRIVATE ${CMAKE_DL_LIBS})
  endif()
  target_compile_definitions(${exe} PRIVATE TAKO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Shared test helpers: #include "support/…" (tests/support).
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  tako_set_flags(${exe})
  # Extra environment goes through `cmake -E env` in front of the test program (for
  # discovery and for every test): an ENVIRONMENT list passed through
  # gtest_discover_tests' PROPERTIES is split into separate arguments and only its first
  # entry survived.
  if(ARG_ENVIRONMENT)
    set_property(TARGET ${exe} PROPERTY CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env ${ARG_ENVIRONMENT})
  endif()
  set(props ENVIRONMENT "TAKO_CONTENT_DIR=${PROJECT_SOURCE_DIR}/content")
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  else()
    list(APPEND props LABELS "${module}")
  endif()
  gtest_discover_tests(${exe} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${module}." PROPERTIES ${props})
endfunction()

# tako_add_tool(NAME SOURCES ... LIBS ...): a command-line program in build/bin.
function(tako_add_tool name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE TAKO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tako_set_flags(${name})
endfunction()

# tako_add_benchmark(NAME SOURCES ... LIBS ...): Google Benchmark executable.
function(tako_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE TAKO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tako_set_flags(${name})
endfunction()
