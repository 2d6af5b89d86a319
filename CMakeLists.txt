# Tako — one build; every engine module is a target `tako_<module>`.
cmake_minimum_required(VERSION 3.25)
project(Tako VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(TAKO_WERROR "Treat warnings as errors" ON)
option(TAKO_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(TAKO_TSAN "Build with ThreadSanitizer" OFF)

include(cmake/TakoModules.cmake)
include(cmake/TakoDependencies.cmake)

enable_testing()

# Modules, tests and tools are discovered by folder: re-configure when a folder
# gains or loses an entry, so a new module is built without a manual cmake run.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/engine ${CMAKE_CURRENT_SOURCE_DIR}/tests
  ${CMAKE_CURRENT_SOURCE_DIR}/tools ${CMAKE_CURRENT_SOURCE_DIR}/tools/bench)

# Engine modules in their one-way order (docs/DESIGN.md). A module may link
# only modules listed before it; tako_add_module() refuses anything else.
set(TAKO_MODULE_ORDER core aero fluid physics sim haptics assets render debug)
foreach(module IN LISTS TAKO_MODULE_ORDER)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/engine/${module}/CMakeLists.txt)
    add_subdirectory(engine/${module})
  endif()
endforeach()

# Programs on top of the engine, then their tests.
foreach(dir game tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(tests)
