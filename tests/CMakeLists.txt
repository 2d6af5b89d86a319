include(GoogleTest)
# Every folder here with a CMakeLists.txt is a test suite: one per engine module
# (tests/<module>/, in the module order), then the programs' and the cross-module
# suites (tools, game, scenarios, integration, regress, robust, fuzz, …) by name.
set(tako_test_dirs ${TAKO_MODULE_ORDER})
file(GLOB tako_test_entries RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT tako_test_entries)
foreach(entry IN LISTS tako_test_entries)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${entry} AND NOT entry IN_LIST tako_test_dirs)
    list(APPEND tako_test_dirs ${entry})
  endif()
endforeach()
foreach(dir IN LISTS tako_test_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
