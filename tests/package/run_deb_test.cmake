# The packages: runs cpack -G DEB and -G TGZ on the build tree into ALLAN_SCRATCH_DIR, then checks that each
# holds the command, the headers, the library, the CMake package, allan.pc and the man page, that the .deb
# declares its dependencies, and that the packaged command prints its version.
# Inputs: ALLAN_BINARY_DIR, ALLAN_SCRATCH_DIR, ALLAN_VERSION, ALLAN_CPACK, ALLAN_DPKG_DEB.

include("${CMAKE_CURRENT_LIST_DIR}/checked_run.cmake")

# Each path (a regular expression, after the package's root) must be a line of LISTING.
function(expect_contents what listing)
  foreach(path IN ITEMS "bin/allan" "include/allan/allan\\.hpp" "include/allan/variance\\.hpp"
                        "include/allan/version\\.hpp" "include/allan/io/export\\.hpp" "lib[^ ]*/liballan_io\\.(a|so)"
                        "lib[^ ]*/cmake/allan/allanConfig\\.cmake" "lib[^ ]*/cmake/allan/allanConfigVersion\\.cmake"
                        "lib[^ ]*/cmake/allan/allanTargets\\.cmake" "lib[^ ]*/cmake/allan/allanIoTargets\\.cmake"
                        "lib[^ ]*/cmake/allan/FindGeographicLib\\.cmake" "lib[^ ]*/pkgconfig/allan\\.pc"
                        "share/man/man1/allan\\.1")
    if(NOT listing MATCHES "/${path}(\n|$)")
      message(FATAL_ERROR "the ${what} lacks ${path}:\n${listing}")
    endif()
  endforeach()
endfunction()

file(REMOVE_RECURSE "${ALLAN_SCRATCH_DIR}")
file(MAKE_DIRECTORY "${ALLAN_SCRATCH_DIR}")
foreach(generator IN ITEMS DEB TGZ)
  checked_run(out ${CMAKE_COMMAND} -E chdir "${ALLAN_SCRATCH_DIR}"
          ${ALLAN_CPACK} -G ${generator} --config "${ALLAN_BINARY_DIR}/CPackConfig.cmake" -B "${ALLAN_SCRATCH_DIR}")
  message(STATUS "${out}")
endforeach()

file(GLOB deb "${ALLAN_SCRATCH_DIR}/*.deb")
file(GLOB tgz "${ALLAN_SCRATCH_DIR}/*.tar.gz")
list(LENGTH deb debs)
list(LENGTH tgz tgzs)
if(NOT debs EQUAL 1 OR NOT tgzs EQUAL 1)
  message(FATAL_ERROR "expected one .deb and one .tar.gz in ${ALLAN_SCRATCH_DIR}: ${deb} ${tgz}")
endif()

# dpkg-deb -c prints `ls -l`-like lines ending in ./usr/...; keep the paths.
checked_run(listing ${ALLAN_DPKG_DEB} -c "${deb}")
string(REGEX REPLACE "[^\n]* \\./" "./" listing "${listing}")
expect_contents(".deb" "${listing}")
checked_run(tar_listing ${CMAKE_COMMAND} -E tar tzf "${tgz}")
expect_contents(".tar.gz" "${tar_listing}")

checked_run(version_field ${ALLAN_DPKG_DEB} -f "${deb}" Version)
checked_run(depends ${ALLAN_DPKG_DEB} -f "${deb}" Depends)
message(STATUS "Version: ${version_field}Depends: ${depends}")
string(STRIP "${version_field}" version_field)
if(NOT version_field STREQUAL ALLAN_VERSION)
  message(FATAL_ERROR "the .deb's version is ${version_field}, the project's ${ALLAN_VERSION}")
endif()
# dpkg-shlibdeps adds the command's run-time libraries (libc6, GeographicLib's); the headers need Eigen.
foreach(dependency IN ITEMS "libc6" "libgeographiclib" "libeigen3-dev")
  string(FIND "${depends}" "${dependency}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the .deb does not depend on ${dependency}: ${depends}")
  endif()
endforeach()

# The packaged command itself runs and says its version.
set(root "${ALLAN_SCRATCH_DIR}/root")
checked_run(out ${ALLAN_DPKG_DEB} -x "${deb}" "${root}")
file(GLOB_RECURSE command "${root}/*/bin/allan")
checked_run(printed ${command} --version)
if(NOT printed STREQUAL "allan ${ALLAN_VERSION}\n")
  message(FATAL_ERROR "the packaged allan --version printed '${printed}'")
endif()
