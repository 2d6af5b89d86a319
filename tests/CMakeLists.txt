include(GoogleTest)
# One folder per engine module (tests/<module>/), plus tests of the programs.
foreach(module IN LISTS TAKO_MODULE_ORDER ITEMS tools game scenarios integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
