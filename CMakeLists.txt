cmake_minimum_required(VERSION 3.20)
project(allan VERSION 0.1.0
        DESCRIPTION "Allan-variance analysis of GNSS positioning errors and other error series"
        LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(GenerateExportHeader)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(allan_warnings)
include(allan_sanitizers)

# Every option is listed in README.md ("Build options"). As a subproject (add_subdirectory, FetchContent)
# allan builds only the two libraries: no command, tests, examples or install rules unless asked for.
option(ALLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(ALLAN_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(ALLAN_BUILD_CLI "Build the allan command (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(ALLAN_INSTALL "Add allan's install rules (headers, libraries, command, CMake and pkg-config files)"
       ${PROJECT_IS_TOP_LEVEL})

# A parent project's build type is its own business.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math: chi-square quantiles
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)  # allan/parallel.hpp
find_package(nlohmann_json 3.10 REQUIRED)  # header-only, inside allan_io (to_json) and the command
# cmake/FindGeographicLib.cmake: GeographicLib's config package if installed, else the header and library
# (Debian ships no config package); either way the imported target GeographicLib::GeographicLib. Put
# first, so that a parent project's own FindGeographicLib (one setting only variables) is not taken.
set(allan_saved_module_path "${CMAKE_MODULE_PATH}")
list(PREPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
find_package(GeographicLib REQUIRED)
set(CMAKE_MODULE_PATH "${allan_saved_module_path}")

# The version header, generated from project(VERSION) into the build tree and installed with the others.
set(ALLAN_GENERATED_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
configure_file(cmake/version.hpp.in "${ALLAN_GENERATED_INCLUDE_DIR}/allan/version.hpp" @ONLY)

# Both libraries are static by default, shared with BUILD_SHARED_LIBS=ON. Before 1.0 a minor version may
# break the ABI, so the soname carries major.minor (liballan.so.0.1) until then.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(ALLAN_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(ALLAN_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()

# --- allan::allan: the kernels (templates, in the headers) and the compiled numerics -------------------
# The Allan-variance kernels stay templates in the headers; the fit, the models, Kalman, PSD, the simulator,
# EDF tables and chi-square quantiles are compiled once here, so that including <allan/allan.hpp> costs
# little more than <Eigen/Dense> (benchmarks/README.md, "Compile cost").
add_library(allan
  src/core/confidence.cpp
  src/core/curve_builder.cpp
  src/core/edf.cpp
  src/core/expected_statistic.cpp
  src/core/fit.cpp
  src/core/fit_check.cpp
  src/core/imu.cpp
  src/core/kalman.cpp
  src/core/model_spec.cpp
  src/core/modified_scan.cpp
  src/core/normal_generator.cpp
  src/core/models.cpp
  src/core/noise_id.cpp
  src/core/non_negative_least_squares.cpp
  src/core/psd.cpp
  src/core/read_off.cpp
  src/core/resolution.cpp
  src/core/simd_kernels.cpp
  src/core/simulate.cpp
  src/core/slopes.cpp
  src/core/term_traits.cpp
  src/core/theo.cpp
  src/core/theo1_tables.cpp
  src/core/time_error.cpp
)
add_library(allan::allan ALIAS allan)
set_target_properties(allan PROPERTIES POSITION_INDEPENDENT_CODE ON VERSION ${PROJECT_VERSION} SOVERSION ${ALLAN_SOVERSION})
target_include_directories(allan PUBLIC "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
                                        "$<BUILD_INTERFACE:${ALLAN_GENERATED_INCLUDE_DIR}>"
                                        "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_compile_features(allan PUBLIC cxx_std_17)
# Boost.Math (chi-square quantiles, digamma) is used only inside the library: header-only, so nothing of it
# is linked or exported, and a consumer needs only Eigen.
target_link_libraries(allan PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:Boost::headers>)
allan_target_warnings(allan)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Its code was in the headers, which pass a consumer's -Wsign-conversion (tests/strict_headers): kept so.
  target_compile_options(allan PRIVATE -Wsign-conversion)
endif()
allan_target_sanitizers(allan)

# --- allan::io: the compiled readers ---------------------------------------------------------------
add_library(allan_io
  src/io/binary_series.cpp
  src/io/file_text.cpp
  src/io/geodesy.cpp
  src/io/gnss_errors.cpp
  src/io/gsi_coordinates.cpp
  src/io/imu_config.cpp
  src/io/imu_log.cpp
  src/io/json_pieces.cpp
  src/io/nmea.cpp
  src/io/output_file.cpp
  src/io/pbo_pos.cpp
  src/io/results.cpp
  src/io/rtklib_pos.cpp
  src/io/solution_reader.cpp
  src/io/text_series.cpp
  src/io/ubx.cpp
  src/report/analysis_plots.cpp
  src/report/svg_plot.cpp
)
add_library(allan::io ALIAS allan_io)
set_target_properties(allan_io PROPERTIES EXPORT_NAME io OUTPUT_NAME allan_io POSITION_INDEPENDENT_CODE ON
                                          VERSION ${PROJECT_VERSION} SOVERSION ${ALLAN_SOVERSION})
# <allan/io/export.hpp>: ALLAN_IO_EXPORT for declarations of a shared allan_io (ALLAN_IO_STATIC_DEFINE when static).
generate_export_header(allan_io BASE_NAME allan_io
                       EXPORT_FILE_NAME "${ALLAN_GENERATED_INCLUDE_DIR}/allan/io/export.hpp")
get_target_property(allan_io_type allan_io TYPE)
if(allan_io_type STREQUAL "STATIC_LIBRARY")
  target_compile_definitions(allan_io PUBLIC ALLAN_IO_STATIC_DEFINE)
endif()
target_link_libraries(allan_io PUBLIC allan::allan PRIVATE ZLIB::ZLIB GeographicLib::GeographicLib
                                                          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
allan_target_warnings(allan_io)
allan_target_sanitizers(allan_io)

# --- the allan command ----------------------------------------------------------------------------
if(ALLAN_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_executable(allan_cli src/cli/main.cpp src/cli/dev_command.cpp src/cli/errors_command.cpp src/cli/model_command.cpp
                           src/cli/series_input.cpp src/cli/fit_command.cpp src/cli/psd_command.cpp
                           src/cli/json_output.cpp src/cli/solution_options.cpp src/cli/analyze_command.cpp
                           src/cli/kalman_command.cpp src/cli/gap_options.cpp src/cli/output_file.cpp
                           src/cli/tau_options.cpp src/cli/statistic_option.cpp
                           src/cli/stream_input.cpp src/cli/fit_options.cpp src/cli/imu_command.cpp)
  set_target_properties(allan_cli PROPERTIES OUTPUT_NAME allan)
  target_link_libraries(allan_cli PRIVATE allan::allan allan::io CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_include_directories(allan_cli PRIVATE src)  # io/json_pieces.hpp, the JSON it shares with allan_io
  allan_target_warnings(allan_cli)
  allan_target_sanitizers(allan_cli)
  if(ALLAN_INSTALL)
    install(TARGETS allan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    configure_file(docs/allan.1 "${PROJECT_BINARY_DIR}/allan.1" @ONLY)  # the version from project()
    install(FILES "${PROJECT_BINARY_DIR}/allan.1" DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
  endif()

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

# --- install, package config, pkg-config --------------------------------------------------------
# Two export sets, so that a project using only allan::allan needs none of allan::io's dependencies
# (cmake/allanConfig.cmake.in loads allanIoTargets.cmake only when zlib and GeographicLib are found).
if(ALLAN_INSTALL)
  install(DIRECTORY include/ "${ALLAN_GENERATED_INCLUDE_DIR}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS allan EXPORT allanTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(TARGETS allan_io EXPORT allanIoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set(ALLAN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/allan)
  install(EXPORT allanTargets NAMESPACE allan:: DESTINATION ${ALLAN_CMAKE_DIR})
  install(EXPORT allanIoTargets NAMESPACE allan:: DESTINATION ${ALLAN_CMAKE_DIR})
  configure_package_config_file(cmake/allanConfig.cmake.in "${PROJECT_BINARY_DIR}/allanConfig.cmake"
                                INSTALL_DESTINATION ${ALLAN_CMAKE_DIR})
  # Not ARCH_INDEPENDENT: liballan and liballan_io are compiled for one architecture. Before 1.0 only the same minor
  # version is compatible (0.2 may break 0.1's interface).
  if(PROJECT_VERSION_MAJOR EQUAL 0)
    set(allan_compatibility SameMinorVersion)
  else()
    set(allan_compatibility SameMajorVersion)
  endif()
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/allanConfigVersion.cmake"
                                   COMPATIBILITY ${allan_compatibility})
  install(FILES "${PROJECT_BINARY_DIR}/allanConfig.cmake" "${PROJECT_BINARY_DIR}/allanConfigVersion.cmake"
                cmake/FindGeographicLib.cmake
          DESTINATION ${ALLAN_CMAKE_DIR})

  # allan.pc: paths relative to the file's own folder (${pcfiledir}), so the tree stays relocatable.
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(ALLAN_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
    set(ALLAN_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
    set(ALLAN_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
  else()
    file(RELATIVE_PATH pc_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
    string(REGEX REPLACE "/$" "" pc_up "${pc_up}")
    set(ALLAN_PC_PREFIX "\${pcfiledir}/${pc_up}")
    set(ALLAN_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
    set(ALLAN_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  # A static liballan_io needs zlib and GeographicLib on every link line; a shared one only on its own.
  if(allan_io_type STREQUAL "STATIC_LIBRARY")
    set(ALLAN_PC_REQUIRES "eigen3 >= 3.4, zlib, geographiclib")
    set(ALLAN_PC_REQUIRES_PRIVATE "")
    set(ALLAN_PC_CFLAGS " -DALLAN_IO_STATIC_DEFINE")
  else()
    set(ALLAN_PC_REQUIRES "eigen3 >= 3.4")
    set(ALLAN_PC_REQUIRES_PRIVATE "zlib, geographiclib")
    set(ALLAN_PC_CFLAGS "")
  endif()
  configure_file(cmake/allan.pc.in "${PROJECT_BINARY_DIR}/allan.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/allan.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

# --- packages: cpack -G DEB / -G TGZ from the build folder (the `package` workflow preset) ----------
if(PROJECT_IS_TOP_LEVEL AND ALLAN_INSTALL)
  include(cmake/allan_cpack.cmake)
endif()

# --- the API reference: `cmake --build BUILD --target docs` (with doxygen; BUILD/docs/html/index.html) -----
if(PROJECT_IS_TOP_LEVEL)
  find_package(Doxygen QUIET)
  if(TARGET Doxygen::doxygen)
    set(ALLAN_DOCS_OUTPUT "${PROJECT_BINARY_DIR}/docs")
    set(ALLAN_DOCS_WARN_AS_ERROR NO)
    configure_file(docs/Doxyfile.in "${PROJECT_BINARY_DIR}/Doxyfile" @ONLY)
    # The same with every warning an error, for the docs_api_reference test.
    set(ALLAN_DOCS_OUTPUT "${PROJECT_BINARY_DIR}/docs_check")
    set(ALLAN_DOCS_WARN_AS_ERROR FAIL_ON_WARNINGS)
    configure_file(docs/Doxyfile.in "${PROJECT_BINARY_DIR}/Doxyfile.check" @ONLY)
    add_custom_target(docs COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile"
                      COMMENT "doxygen: the API reference in ${PROJECT_BINARY_DIR}/docs/html" VERBATIM)
  endif()
endif()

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
