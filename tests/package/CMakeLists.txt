# A standalone consumer of the installed allan package, built the way a user's project builds it.
cmake_minimum_required(VERSION 3.20)
project(allan_package_consumer LANGUAGES CXX)

find_package(allan 0.1 REQUIRED)
if(NOT TARGET allan::io)
  message(FATAL_ERROR "find_package(allan) found zlib and GeographicLib here, yet gave no allan::io")
endif()
# The config version file must say the version the test expects (the source tree's project(VERSION)).
if(DEFINED ALLAN_EXPECTED_VERSION AND NOT allan_VERSION STREQUAL ALLAN_EXPECTED_VERSION)
  message(FATAL_ERROR "allanConfigVersion.cmake says ${allan_VERSION}, the sources ${ALLAN_EXPECTED_VERSION}")
endif()

add_executable(consumer consumer.cpp)
set_target_properties(consumer PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)  # std::span input
target_link_libraries(consumer PRIVATE allan::allan allan::io)
target_compile_definitions(consumer PRIVATE ALLAN_PACKAGE_VERSION="${allan_VERSION}")
