# The installed package, used as a user's project uses it. One step per CTest test (cmake -P this file):
#   install      cmake --install the build tree into a staging folder, then move it to ALLAN_SCRATCH_DIR/prefix
#                (so any absolute path baked into the exports breaks the steps below) and look for such paths;
#   consumer     configure, build and run tests/package against the prefix (allan::allan + allan::io);
#   header_only  the same for tests/package/header_only (allan::allan alone) with zlib, GeographicLib and
#                Boost hidden, and check that asking for COMPONENTS io then fails;
#   pkgconfig    compile tests/package/pkgconfig_consumer.cpp with `pkg-config --cflags --libs allan` only.
# Inputs: ALLAN_PACKAGE_STEP, ALLAN_BINARY_DIR, ALLAN_SOURCE_DIR (tests/package), ALLAN_SCRATCH_DIR,
# ALLAN_TEST_DATA_DIR, ALLAN_CONFIG, ALLAN_VERSION, ALLAN_EXPECT_COMMAND (bin/allan and its man page are
# installed), ALLAN_CONSUMER_FLAGS (compile and link flags, may be empty),
# ALLAN_CXX_COMPILER and ALLAN_PKG_CONFIG (pkgconfig step).

include("${CMAKE_CURRENT_LIST_DIR}/checked_run.cmake")
function(step)
  checked_run(out ${ARGN})
  message(STATUS "${out}")
endfunction()

# Configures and builds the consumer project SOURCE in BUILD against the prefix.
function(consumer_build source build)
  cmake_parse_arguments(arg "" "" "ARGS" ${ARGN})
  file(REMOVE_RECURSE "${build}")
  step(${CMAKE_COMMAND} -S "${source}" -B "${build}" "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_BUILD_TYPE=Release
       "-DCMAKE_CXX_FLAGS=${ALLAN_CONSUMER_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${ALLAN_CONSUMER_FLAGS}" ${arg_ARGS})
  step(${CMAKE_COMMAND} --build "${build}")
endfunction()

set(prefix "${ALLAN_SCRATCH_DIR}/prefix")
set(phase_dat "${ALLAN_TEST_DATA_DIR}/stable32/PHASE.DAT")

if(ALLAN_PACKAGE_STEP STREQUAL "install")
  set(staging "${ALLAN_SCRATCH_DIR}/staging")
  file(REMOVE_RECURSE "${ALLAN_SCRATCH_DIR}")
  set(config_args)
  if(ALLAN_CONFIG)
    set(config_args --config ${ALLAN_CONFIG})
  endif()
  step(${CMAKE_COMMAND} --install "${ALLAN_BINARY_DIR}" --prefix "${staging}" ${config_args})
  file(RENAME "${staging}" "${prefix}")
  set(expected include/allan/allan.hpp include/allan/version.hpp include/allan/io/export.hpp)
  if(ALLAN_EXPECT_COMMAND)
    list(APPEND expected bin/allan share/man/man1/allan.1)
  endif()
  foreach(installed IN LISTS expected)
    if(NOT EXISTS "${prefix}/${installed}")
      message(FATAL_ERROR "${installed} was not installed")
    endif()
  endforeach()
  if(ALLAN_EXPECT_COMMAND)
    file(READ "${prefix}/share/man/man1/allan.1" man_page)
    string(FIND "${man_page}" ".TH ALLAN 1 \"\" \"allan ${ALLAN_VERSION}\"" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the installed man page does not say version ${ALLAN_VERSION}")
    endif()
  endif()
  # Relocatable: no file of the CMake package or allan.pc names the install folder or a library's path.
  file(GLOB_RECURSE package_files "${prefix}/lib*/cmake/allan/*" "${prefix}/lib*/pkgconfig/allan.pc")
  list(LENGTH package_files count)
  if(count LESS 6)
    message(FATAL_ERROR "expected the CMake package (5 files) and allan.pc, found: ${package_files}")
  endif()
  foreach(file IN LISTS package_files)
    file(READ "${file}" text)
    foreach(absolute IN ITEMS "${staging}" "${ALLAN_BINARY_DIR}" "/usr/lib" "/usr/include" "libGeographicLib.so" "libz.so")
      string(FIND "${text}" "${absolute}" at)
      if(NOT at EQUAL -1)
        message(FATAL_ERROR "${file} names the path ${absolute}: the package is not relocatable")
      endif()
    endforeach()
  endforeach()

elseif(ALLAN_PACKAGE_STEP STREQUAL "consumer")
  set(build "${ALLAN_SCRATCH_DIR}/consumer")
  consumer_build("${ALLAN_SOURCE_DIR}" "${build}" ARGS "-DALLAN_EXPECTED_VERSION=${ALLAN_VERSION}")
  step("${build}/consumer" "${phase_dat}")

elseif(ALLAN_PACKAGE_STEP STREQUAL "header_only")
  set(hidden -DCMAKE_DISABLE_FIND_PACKAGE_ZLIB=ON -DCMAKE_DISABLE_FIND_PACKAGE_GeographicLib=ON
             -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON)  # Boost.Math is inside liballan only
  set(build "${ALLAN_SCRATCH_DIR}/header_only")
  consumer_build("${ALLAN_SOURCE_DIR}/header_only" "${build}" ARGS ${hidden})
  step("${build}/header_only_consumer")
  # COMPONENTS io on the same machine: a configure error that names the missing dependency.
  set(io_build "${ALLAN_SCRATCH_DIR}/header_only_io")
  file(REMOVE_RECURSE "${io_build}")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${ALLAN_SOURCE_DIR}/header_only" -B "${io_build}"
                          "-DCMAKE_PREFIX_PATH=${prefix}" -DALLAN_REQUIRE_IO=ON ${hidden}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "ZLIB|GeographicLib")
    message(FATAL_ERROR "find_package(allan COMPONENTS io) without zlib and GeographicLib did not fail on them "
                        "(${rc}):\n${out}\n${err}")
  endif()

elseif(ALLAN_PACKAGE_STEP STREQUAL "pkgconfig")
  file(GLOB pc_dir LIST_DIRECTORIES true "${prefix}/lib*/pkgconfig")
  execute_process(COMMAND ${CMAKE_COMMAND} -E env "PKG_CONFIG_PATH=${pc_dir}" ${ALLAN_PKG_CONFIG} --cflags --libs allan
                  RESULT_VARIABLE rc OUTPUT_VARIABLE flags ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags --libs allan failed (${rc}): ${err}")
  endif()
  message(STATUS "pkg-config --cflags --libs allan: ${flags}")
  string(FIND "${flags}" "-I${prefix}/" moved_prefix_at)
  if(NOT flags MATCHES "-I[^ ]*eigen3" OR NOT flags MATCHES "-lallan_io" OR moved_prefix_at EQUAL -1)
    message(FATAL_ERROR "allan.pc lacks Eigen's include folder, -lallan_io or the moved prefix: ${flags}")
  endif()
  separate_arguments(flags UNIX_COMMAND "${flags}")
  separate_arguments(consumer_flags UNIX_COMMAND "${ALLAN_CONSUMER_FLAGS}")
  set(exe "${ALLAN_SCRATCH_DIR}/pkgconfig_consumer")
  step(${ALLAN_CXX_COMPILER} -std=c++17 -O1 ${consumer_flags} "${ALLAN_SOURCE_DIR}/pkgconfig_consumer.cpp"
       -o "${exe}" ${flags})
  # A shared liballan_io is found at run time through LD_LIBRARY_PATH (pkg-config gives no rpath).
  file(GLOB lib_dir LIST_DIRECTORIES true "${prefix}/lib*")
  step(${CMAKE_COMMAND} -E env "LD_LIBRARY_PATH=${lib_dir}" "${exe}" "${phase_dat}")

else()
  message(FATAL_ERROR "unknown ALLAN_PACKAGE_STEP '${ALLAN_PACKAGE_STEP}'")
endif()
