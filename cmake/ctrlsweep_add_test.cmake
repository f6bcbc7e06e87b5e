# ctrlsweep_add_test(NAME name SOURCES a.cpp ... [LIBS lib ...] [LABELS l ...])
# Declares one GoogleTest executable and registers each of its tests with ctest.
include(GoogleTest)
function(ctrlsweep_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${ARG_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  ctrlsweep_set_warnings(${ARG_NAME})
  # GCC 12 at -O3 reports -Wrestrict inside libstdc++ for plain std::string
  # concatenation (GCC bug 105329, a false positive); the tests concatenate a lot.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${ARG_NAME} PRIVATE -Wno-restrict)
  endif()
  gtest_discover_tests(${ARG_NAME} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()
