# libFuzzer programs, one per loader (FuzzTargets.h). Clang only, in a build of their
# own where every library carries the fuzzer's coverage and the sanitizers:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DTAKO_FUZZ=ON -DTAKO_WERROR=OFF \
#     -DCMAKE_C_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" \
#     -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined"
# `./tako fuzz` does exactly that in build-fuzz/ and runs them. The normal build replays
# the same targets over the committed corpora (tests/fuzz) without libFuzzer.
if(NOT TAKO_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "TAKO_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++")
endif()

add_library(tako_fuzz_targets STATIC
  FuzzSupport.cpp ContentTarget.cpp CoefficientTarget.cpp HeightmapTarget.cpp OscTarget.cpp MeshTarget.cpp)
target_link_libraries(tako_fuzz_targets PUBLIC tako::assets tako::haptics)
target_include_directories(tako_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
tako_set_flags(tako_fuzz_targets)

# NAME=function: the program tako-fuzz-NAME, its corpus tests/fuzz/corpus/NAME.
foreach(pair content=contentFile coefficients=coefficientTable heightmap=heightmapImage osc=oscMessages meshes=meshFile)
  string(REPLACE "=" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 function)
  add_executable(tako-fuzz-${name} FuzzMain.cpp)
  target_compile_definitions(tako-fuzz-${name} PRIVATE TAKO_FUZZ_TARGET=${function})
  target_link_libraries(tako-fuzz-${name} PRIVATE tako_fuzz_targets)
  target_link_options(tako-fuzz-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  tako_set_flags(tako-fuzz-${name})
  # A short run (5 s) as a test of this build: new inputs go to the build's own corpus,
  # the committed one is only read; a crash leaves its input in fuzz-artifacts/NAME/.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz-corpus/${name} ${CMAKE_BINARY_DIR}/fuzz-artifacts/${name})
  add_test(NAME libfuzzer.${name}
           COMMAND tako-fuzz-${name} -max_total_time=5 -rss_limit_mb=2048 -timeout=10
                   -artifact_prefix=${CMAKE_BINARY_DIR}/fuzz-artifacts/${name}/
                   ${CMAKE_BINARY_DIR}/fuzz-corpus/${name} ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
  set_tests_properties(libfuzzer.${name} PROPERTIES LABELS libfuzzer
                       ENVIRONMENT "TAKO_CONTENT_DIR=${PROJECT_SOURCE_DIR}/content")
endforeach()
