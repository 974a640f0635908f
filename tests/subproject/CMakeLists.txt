# A parent project that takes allan in with add_subdirectory, as FetchContent does. Configuring it checks
# what allan may and may not do there; run_subproject_test.cmake configures it with and without options.
# Inputs: ALLAN_SOURCE_DIR; ALLAN_EXPECT_CLI (ON when the test set ALLAN_BUILD_CLI=ON).
cmake_minimum_required(VERSION 3.20)
project(allan_subproject_parent LANGUAGES CXX)
include(CTest)  # the parent's own tests are on; allan's must stay off

set(build_type_before "$CACHE{CMAKE_BUILD_TYPE}")
add_subdirectory("${ALLAN_SOURCE_DIR}" allan)

if(NOT "$CACHE{CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}" OR NOT "${CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}")
  message(FATAL_ERROR "allan changed the parent's CMAKE_BUILD_TYPE from '${build_type_before}' to '${CMAKE_BUILD_TYPE}'")
endif()
foreach(target IN ITEMS allan::allan allan::io)
  if(NOT TARGET ${target})
    message(FATAL_ERROR "allan as a subproject gave no ${target}")
  endif()
endforeach()
if(ALLAN_EXPECT_CLI AND NOT TARGET allan_cli)
  message(FATAL_ERROR "ALLAN_BUILD_CLI=ON gave no allan_cli")
elseif(NOT ALLAN_EXPECT_CLI AND TARGET allan_cli)
  message(FATAL_ERROR "allan as a subproject builds its command by default")
endif()
foreach(target IN ITEMS variance_test package_consumer overlapping_adev variance_benchmark)
  if(TARGET ${target})
    message(FATAL_ERROR "allan as a subproject added its test, example or benchmark target ${target}")
  endif()
endforeach()

add_executable(parent_uses_allan parent_uses_allan.cpp)
target_link_libraries(parent_uses_allan PRIVATE allan::allan)
