# A consumer of the installed package that uses only allan::allan (the headers and liballan). The test
# configures it with find_package(ZLIB), (GeographicLib) and (Boost) disabled, as on a machine without them: it must
# still find allan, without allan::io; with ALLAN_REQUIRE_IO=ON (COMPONENTS io) it must fail.
cmake_minimum_required(VERSION 3.20)
project(allan_header_only_consumer LANGUAGES CXX)

option(ALLAN_REQUIRE_IO "ask for the io component (the test expects this configuration to fail)" OFF)
if(ALLAN_REQUIRE_IO)
  find_package(allan 0.1 REQUIRED COMPONENTS io)
  return()
endif()

find_package(allan 0.1 REQUIRED)
foreach(target IN ITEMS allan::io ZLIB::ZLIB GeographicLib::GeographicLib)
  if(TARGET ${target})
    message(FATAL_ERROR "find_package(allan) without zlib and GeographicLib defined ${target}")
  endif()
endforeach()

add_executable(header_only_consumer header_only_consumer.cpp)
target_link_libraries(header_only_consumer PRIVATE allan::allan)
target_compile_definitions(header_only_consumer PRIVATE ALLAN_PACKAGE_VERSION="${allan_VERSION}")
