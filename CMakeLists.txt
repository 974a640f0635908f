cmake_minimum_required(VERSION 3.20)
project(allan VERSION 0.1.0
        DESCRIPTION "Allan-variance analysis of GNSS positioning errors and other error series"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(allan_warnings)
include(allan_sanitizers)

option(ALLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(ALLAN_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(ALLAN_BUILD_CLI "Build the allan command" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math: chi-square quantiles
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)  # allan/parallel.hpp
# Debian's libgeographiclib-dev ships a find module, not a package config.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

# --- allan::allan: the header-only kernels -------------------------------------------------------
add_library(allan INTERFACE)
add_library(allan::allan ALIAS allan)
target_include_directories(allan INTERFACE "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
                                           "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_compile_features(allan INTERFACE cxx_std_17)
target_link_libraries(allan INTERFACE Eigen3::Eigen Boost::headers Threads::Threads)

# --- allan::io: the compiled readers ---------------------------------------------------------------
add_library(allan_io
  src/io/binary_series.cpp
  src/io/file_text.cpp
  src/io/geodesy.cpp
  src/io/gnss_errors.cpp
  src/io/gsi_coordinates.cpp
  src/io/nmea.cpp
  src/io/output_file.cpp
  src/io/pbo_pos.cpp
  src/io/rtklib_pos.cpp
  src/io/solution_reader.cpp
  src/io/text_series.cpp
  src/io/ubx.cpp
  src/report/analysis_plots.cpp
  src/report/svg_plot.cpp
)
add_library(allan::io ALIAS allan_io)
set_target_properties(allan_io PROPERTIES EXPORT_NAME io OUTPUT_NAME allan_io POSITION_INDEPENDENT_CODE ON)
target_link_libraries(allan_io PUBLIC allan::allan PRIVATE ZLIB::ZLIB ${GeographicLib_LIBRARIES})
target_include_directories(allan_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
allan_target_warnings(allan_io)
allan_target_sanitizers(allan_io)

# --- the allan command ----------------------------------------------------------------------------
if(ALLAN_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  add_executable(allan_cli src/cli/main.cpp src/cli/dev_command.cpp src/cli/errors_command.cpp src/cli/model_command.cpp
                           src/cli/series_input.cpp src/cli/fit_command.cpp src/cli/psd_command.cpp
                           src/cli/json_output.cpp src/cli/solution_options.cpp src/cli/analyze_command.cpp
                           src/cli/kalman_command.cpp src/cli/gap_options.cpp src/cli/output_file.cpp
                           src/cli/tau_options.cpp src/cli/statistic_option.cpp
                           src/cli/stream_input.cpp)
  set_target_properties(allan_cli PROPERTIES OUTPUT_NAME allan)
  target_link_libraries(allan_cli PRIVATE allan::allan allan::io CLI11::CLI11 nlohmann_json::nlohmann_json)
  allan_target_warnings(allan_cli)
  allan_target_sanitizers(allan_cli)
  install(TARGETS allan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # `cmake --workflow --preset demo`: the main job on the bundled data, printed while it builds.
  if(PROJECT_IS_TOP_LEVEL)
    # The same arguments run as a CTest test (tests/cli), so a broken demo fails the suite.
    set(ALLAN_DEMO_INPUT "${PROJECT_SOURCE_DIR}/examples/data/madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos")
    set(ALLAN_DEMO_ARGS analyze --input "${ALLAN_DEMO_INPUT}"
                        --plot "${PROJECT_BINARY_DIR}/demo_allan_deviation.svg" --psd-plot "${PROJECT_BINARY_DIR}/demo_psd.svg")
    add_custom_target(demo
      COMMAND allan_cli ${ALLAN_DEMO_ARGS}
      COMMENT "allan analyze: one hour of 1 Hz single-point positions of a static antenna (examples/data/madoca_malib_tsukuba_2024)"
      USES_TERMINAL VERBATIM)
  endif()
endif()

# --- install and package config -------------------------------------------------------------------
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS allan allan_io EXPORT allanTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(ALLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/allan)
install(EXPORT allanTargets NAMESPACE allan:: DESTINATION ${ALLAN_CMAKE_DIR})
configure_package_config_file(cmake/allanConfig.cmake.in "${PROJECT_BINARY_DIR}/allanConfig.cmake"
                              INSTALL_DESTINATION ${ALLAN_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/allanConfigVersion.cmake"
                                 COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES "${PROJECT_BINARY_DIR}/allanConfig.cmake" "${PROJECT_BINARY_DIR}/allanConfigVersion.cmake"
        DESTINATION ${ALLAN_CMAKE_DIR})

# --- tests, benchmarks, examples: only when allan is the top-level project -----------------------
if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    add_subdirectory(tests)
  endif()
  if(ALLAN_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
  if(ALLAN_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(ALLAN_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()
