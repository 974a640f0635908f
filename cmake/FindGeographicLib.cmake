# FindGeographicLib: the imported target GeographicLib::GeographicLib, installed with allan's package config.
#
# GeographicLib's own CMake config package is used when there is one (upstream installs
# geographiclib-config.cmake); Debian's libgeographiclib-dev ships none, only a find module that sets
# variables with absolute paths, so this module falls back to finding the header and the library itself.
# Either way the caller links the target by name, and no path of this machine ends up in allan's exports.
#
# Sets GeographicLib_FOUND, GeographicLib_VERSION (when known) and the target GeographicLib::GeographicLib.

if(TARGET GeographicLib::GeographicLib)
  set(GeographicLib_FOUND TRUE)
  return()
endif()

# 1. The config package (GeographicLib 2.x exports GeographicLib::GeographicLib; 1.x a target named in
#    GeographicLib_LIBRARIES).
find_package(GeographicLib CONFIG QUIET)
if(GeographicLib_FOUND)
  if(NOT TARGET GeographicLib::GeographicLib)
    add_library(GeographicLib::GeographicLib INTERFACE IMPORTED)
    set_target_properties(GeographicLib::GeographicLib PROPERTIES
                          INTERFACE_LINK_LIBRARIES "${GeographicLib_LIBRARIES}"
                          INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIRS}")
  endif()
  include(FindPackageHandleStandardArgs)
  find_package_handle_standard_args(GeographicLib CONFIG_MODE)
  return()
endif()

# 2. Module mode: the header and the library on the usual search paths (CMAKE_PREFIX_PATH included).
find_path(GeographicLib_INCLUDE_DIR NAMES GeographicLib/Config.h)
find_library(GeographicLib_LIBRARY NAMES GeographicLib Geographic)
if(GeographicLib_INCLUDE_DIR AND EXISTS "${GeographicLib_INCLUDE_DIR}/GeographicLib/Config.h")
  file(STRINGS "${GeographicLib_INCLUDE_DIR}/GeographicLib/Config.h" _allan_geographiclib_version
       REGEX "^#define GEOGRAPHICLIB_VERSION_STRING \"[^\"]*\"")
  string(REGEX REPLACE ".*\"([^\"]*)\".*" "\\1" GeographicLib_VERSION "${_allan_geographiclib_version}")
  unset(_allan_geographiclib_version)
endif()

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(GeographicLib REQUIRED_VARS GeographicLib_LIBRARY GeographicLib_INCLUDE_DIR
                                  VERSION_VAR GeographicLib_VERSION)
mark_as_advanced(GeographicLib_INCLUDE_DIR GeographicLib_LIBRARY)

if(GeographicLib_FOUND)
  add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
  set_target_properties(GeographicLib::GeographicLib PROPERTIES
                        IMPORTED_LOCATION "${GeographicLib_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${GeographicLib_INCLUDE_DIR}")
endif()
