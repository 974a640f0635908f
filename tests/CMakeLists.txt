find_package(GTest REQUIRED)

set(ALLAN_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

function(allan_add_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  # Boost.Math: the tests' own reference quantiles and special functions (liballan keeps it private).
  target_link_libraries(${name} PRIVATE allan::allan allan::io Boost::headers GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${name} PRIVATE ALLAN_TEST_DATA_DIR="${ALLAN_TEST_DATA_DIR}"
                                             ALLAN_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
  allan_target_warnings(${name})
  allan_target_sanitizers(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

include(GoogleTest)
allan_add_test(tau_grid_test)
allan_add_test(variance_test)
allan_add_test(text_series_test)
allan_add_test(text_series_header_test)
allan_add_test(binary_series_test)
allan_add_test(g17_text_test)
allan_add_test(edf_test)
allan_add_test(confidence_test)
allan_add_test(deviation_test)
allan_add_test(total_test)
allan_add_test(noise_id_test)
allan_add_test(noise_id_consistency_test)
allan_add_test(lag1_while_summing_test)
allan_add_test(models_test)
allan_add_test(model_spec_test)
allan_add_test(read_off_test)
allan_add_test(simulate_test)
allan_add_test(normal_generator_test)
allan_add_test(rtklib_pos_test)
allan_add_test(nmea_test)
allan_add_test(ubx_test)
allan_add_test(pbo_pos_test)
allan_add_test(gsi_coordinates_test)
allan_add_test(gnss_errors_test)
# The geodesy tests compare with GeographicLib's LocalCartesian directly.
target_link_libraries(gnss_errors_test PRIVATE GeographicLib::GeographicLib)
allan_add_test(solution_reader_test)
allan_add_test(fit_test)
allan_add_test(fit_check_test)
allan_add_test(psd_test)
allan_add_test(slopes_test)
allan_add_test(kalman_test)
target_include_directories(kalman_test PRIVATE "${PROJECT_SOURCE_DIR}/examples")  # the Monte-Carlo core of examples/kalman_consistency
allan_add_test(expected_statistic_test)
allan_add_test(gaps_test)
allan_add_test(resolution_test)
allan_add_test(theo_test)
allan_add_test(time_error_test)
allan_add_test(online_allan_test)
# Series held in a std::vector, behind a pointer, in a std::span (C++20) or in a matrix's columns.
allan_add_test(series_inputs_test)
set_target_properties(series_inputs_test PROPERTIES CXX_STANDARD 20 CXX_STANDARD_REQUIRED ON)
allan_add_test(results_output_test)
target_link_libraries(results_output_test PRIVATE nlohmann_json::nlohmann_json)
# The SIMD dispatch (simd.hpp) and the threaded kernels: every path, 1 to 8 threads.
allan_add_test(simd_test)

# The Stable32 and closed-form suites again on each dispatch path the configuring machine runs, on three
# threads (ALLAN_SIMD, ALLAN_THREADS: simd.hpp, parallel.hpp). CI tests on the machine it configures on.
set(allan_simd_paths portable)
if(CMAKE_HOST_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo allan_cpuinfo)
  if(allan_cpuinfo MATCHES "[ \t]avx2[ \n]" AND allan_cpuinfo MATCHES "[ \t]fma[ \n]")
    list(APPEND allan_simd_paths avx2)
  endif()
  if(allan_cpuinfo MATCHES "[ \t]avx512f[ \n]")
    list(APPEND allan_simd_paths avx512)
  endif()
endif()
foreach(allan_path IN LISTS allan_simd_paths)
  foreach(allan_exe deviation_test variance_test total_test gaps_test noise_id_test)
    add_test(NAME ${allan_exe}_simd_${allan_path}_threads3 COMMAND ${allan_exe})
    set_tests_properties(${allan_exe}_simd_${allan_path}_threads3
                         PROPERTIES ENVIRONMENT "ALLAN_SIMD=${allan_path};ALLAN_THREADS=3")
  endforeach()
endforeach()

add_subdirectory(strict_headers)

# The SVG plots (svg_plot.hpp, analysis_plots.hpp), read back by an XML parser.
find_package(EXPAT REQUIRED)
allan_add_test(svg_plot_test)
target_link_libraries(svg_plot_test PRIVATE EXPAT::EXPAT)

if(ALLAN_BUILD_CLI)
  # A test that runs the built command (ALLAN_EXECUTABLE), with the extra libraries it links.
  function(allan_add_cli_test name)
    allan_add_test(${name})
    target_link_libraries(${name} PRIVATE ${ARGN})
    target_compile_definitions(${name} PRIVATE ALLAN_EXECUTABLE="$<TARGET_FILE:allan_cli>")
    add_dependencies(${name} allan_cli)
  endfunction()
  allan_add_cli_test(cli_test nlohmann_json::nlohmann_json)
  # A corpus of bad inputs, each refused in one line with every input file left as it was.
  allan_add_cli_test(cli_bad_input_test ZLIB::ZLIB)
  # allan analyze end to end on the bundled MADOCA files, its JSON, table and plots.
  allan_add_cli_test(cli_analyze_test nlohmann_json::nlohmann_json EXPAT::EXPAT)
  # The command's outputs (src/cli/output_file.hpp), compiled in: they never harm an input.
  allan_add_test(output_file_test ${PROJECT_SOURCE_DIR}/src/cli/output_file.cpp)
  target_include_directories(output_file_test PRIVATE "${PROJECT_SOURCE_DIR}/src/cli")
  # Time windows, resolution and never harming an input, end to end.
  allan_add_cli_test(cli_windows_test nlohmann_json::nlohmann_json)
  # The commands' gap options (tolerant by default, --gaps strict, --min-valid, --fill linear).
  allan_add_cli_test(cli_gaps_test nlohmann_json::nlohmann_json)
  # The grid and statistic options: --taus in seconds, skipped m, --alpha per tau, --stat, bias correction.
  allan_add_cli_test(cli_taus_test nlohmann_json::nlohmann_json)
  # allan dev --stream: the in-memory curve, read in blocks.
  allan_add_cli_test(cli_stream_test nlohmann_json::nlohmann_json)
  # Binary input (.f64, .f32, .npy, --format) and simulate's binary outputs, against text of the same values.
  allan_add_cli_test(cli_binary_test nlohmann_json::nlohmann_json)
  # The global --threads option: byte-identical outputs for any count, bad counts refused.
  allan_add_cli_test(cli_threads_test)
  # Named columns (--columns gx,gy), header lines and --skip-rows, against the numbered columns of the same file.
  allan_add_cli_test(cli_columns_test nlohmann_json::nlohmann_json)
  # allan imu: a simulated six-axis log in every layout, the Kalibr and OpenVINS files (parsed by yaml-cpp), the MPU-6050 log.
  find_package(yaml-cpp REQUIRED)
  allan_add_cli_test(cli_imu_test nlohmann_json::nlohmann_json yaml-cpp)
  add_subdirectory(cli)
endif()

# The installed package, consumed by standalone projects (tests/package) exactly as a user would: one
# install into a scratch prefix (the fixture), then a CMake consumer of allan::allan + allan::io, a
# allan::allan-only one on a machine without zlib and GeographicLib, and a pkg-config one.
# A sanitized install has sanitized archives, so the consumers are then built with the same flags.
if(ALLAN_INSTALL)
  set(consumer_flags "")
  if(ALLAN_SANITIZE)
    set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
  endif()
  find_program(ALLAN_PKG_CONFIG NAMES pkg-config pkgconf)
  set(package_steps install consumer header_only)
  if(ALLAN_PKG_CONFIG)
    list(APPEND package_steps pkgconfig)
  endif()
  foreach(step IN LISTS package_steps)
    add_test(NAME package_${step}
             COMMAND ${CMAKE_COMMAND}
                     -DALLAN_PACKAGE_STEP=${step}
                     -DALLAN_BINARY_DIR=${PROJECT_BINARY_DIR}
                     -DALLAN_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package
                     -DALLAN_SCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_scratch
                     -DALLAN_TEST_DATA_DIR=${ALLAN_TEST_DATA_DIR}
                     -DALLAN_CONFIG=$<CONFIG>
                     -DALLAN_VERSION=${PROJECT_VERSION}
                     -DALLAN_EXPECT_COMMAND=${ALLAN_BUILD_CLI}
                     -DALLAN_CXX_COMPILER=${CMAKE_CXX_COMPILER}
                     -DALLAN_PKG_CONFIG=${ALLAN_PKG_CONFIG}
                     "-DALLAN_CONSUMER_FLAGS=${consumer_flags}"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
    if(step STREQUAL "install")
      set_tests_properties(package_install PROPERTIES TIMEOUT 120 FIXTURES_SETUP allan_installed)
    else()
      set_tests_properties(package_${step} PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED allan_installed)
    endif()
  endforeach()

  # The .deb and .tar.gz that `cpack` makes from this build tree: their contents, the .deb's dependencies,
  # and the packaged command's --version.
  find_program(ALLAN_DPKG_DEB dpkg-deb)
  if(ALLAN_BUILD_CLI AND ALLAN_DPKG_DEB AND EXISTS "${PROJECT_BINARY_DIR}/CPackConfig.cmake")
    add_test(NAME package_deb
             COMMAND ${CMAKE_COMMAND}
                     -DALLAN_BINARY_DIR=${PROJECT_BINARY_DIR}
                     -DALLAN_SCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/deb_scratch
                     -DALLAN_VERSION=${PROJECT_VERSION}
                     -DALLAN_CPACK=${CMAKE_CPACK_COMMAND}
                     -DALLAN_DPKG_DEB=${ALLAN_DPKG_DEB}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_deb_test.cmake)
    set_tests_properties(package_deb PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
  endif()
endif()

if(ALLAN_BUILD_CLI)
  # `allan --version` is "allan " and project(VERSION), on stdout, exit status 0.
  add_test(NAME cli_version
           COMMAND ${CMAKE_COMMAND} -DALLAN_EXECUTABLE=$<TARGET_FILE:allan_cli> -DALLAN_VERSION=${PROJECT_VERSION}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/package/check_version.cmake)
endif()

# allan as a subproject (add_subdirectory) of a parent project: no command, tests or install rules of its own,
# the parent's build type left alone (tests/subproject).
add_test(NAME package_subproject
         COMMAND ${CMAKE_COMMAND}
                 -DALLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DALLAN_PARENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/subproject
                 -DALLAN_SCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/subproject_scratch
                 -DALLAN_VERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/subproject/run_subproject_test.cmake)
set_tests_properties(package_subproject PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Every citation in the sources and documents resolves inside the repository: no old design or style
# document names, no machine paths, and each "docs/design.md §N" names a heading of docs/design.md.
add_test(NAME docs_references
         COMMAND ${CMAKE_COMMAND} -DALLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_references.cmake)
# Every public header is reachable from <allan/allan.hpp>.
add_test(NAME umbrella_header_complete
         COMMAND ${CMAKE_COMMAND} -DALLAN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_umbrella.cmake)
# The API reference builds from the headers' comments without a warning (docs/Doxyfile.in).
if(TARGET Doxygen::doxygen)
  add_test(NAME docs_api_reference COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile.check")
endif()
