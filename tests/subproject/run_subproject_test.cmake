# allan as a subproject (tests/subproject): configured with the defaults and no build type, the parent's
# build type stays empty, there is no allan_cli, the parent's program builds against allan::allan, and
# `cmake --install` installs nothing; with ALLAN_INSTALL=ON and ALLAN_BUILD_CLI=ON the install rules and the
# command are there, and a given build type is kept.
# Inputs: ALLAN_SOURCE_DIR, ALLAN_PARENT_SOURCE_DIR, ALLAN_SCRATCH_DIR, ALLAN_VERSION.

include("${CMAKE_CURRENT_LIST_DIR}/../package/checked_run.cmake")

file(REMOVE_RECURSE "${ALLAN_SCRATCH_DIR}")

# 1. The defaults.
set(build "${ALLAN_SCRATCH_DIR}/default")
checked_run(out ${CMAKE_COMMAND} -S "${ALLAN_PARENT_SOURCE_DIR}" -B "${build}" "-DALLAN_SOURCE_DIR=${ALLAN_SOURCE_DIR}")
checked_run(out ${CMAKE_COMMAND} --build "${build}" --target parent_uses_allan)
checked_run(printed "${build}/parent_uses_allan")
if(NOT printed STREQUAL "${ALLAN_VERSION}\n")
  message(FATAL_ERROR "the parent's program printed '${printed}', not the version ${ALLAN_VERSION}")
endif()
file(READ "${build}/allan/cmake_install.cmake" install_script)
if(install_script MATCHES "file\\(INSTALL")
  message(FATAL_ERROR "allan as a subproject has install rules without ALLAN_INSTALL=ON")
endif()
checked_run(out ${CMAKE_COMMAND} --install "${build}" --prefix "${ALLAN_SCRATCH_DIR}/default_prefix")
file(GLOB_RECURSE installed "${ALLAN_SCRATCH_DIR}/default_prefix/*")
if(installed)
  message(FATAL_ERROR "installing the parent installed allan's files: ${installed}")
endif()

# 2. Asked for: the install rules and the command; the parent's Debug build type kept.
set(build "${ALLAN_SCRATCH_DIR}/install_on")
checked_run(out ${CMAKE_COMMAND} -S "${ALLAN_PARENT_SOURCE_DIR}" -B "${build}" "-DALLAN_SOURCE_DIR=${ALLAN_SOURCE_DIR}"
     -DCMAKE_BUILD_TYPE=Debug -DALLAN_INSTALL=ON -DALLAN_BUILD_CLI=ON -DALLAN_EXPECT_CLI=ON)
file(READ "${build}/allan/cmake_install.cmake" install_script)
if(NOT install_script MATCHES "allanConfig\\.cmake" OR NOT install_script MATCHES "allan\\.1")
  message(FATAL_ERROR "ALLAN_INSTALL=ON gave no install rules for the package config and the man page")
endif()
