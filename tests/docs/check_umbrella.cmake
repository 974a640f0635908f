# Every public header of allan::allan (include/allan/*.hpp) is included by the umbrella <allan/allan.hpp>,
# so that what the README lists is reachable from it. Run as cmake -DALLAN_SOURCE_DIR=… -P this file.
file(GLOB headers RELATIVE "${ALLAN_SOURCE_DIR}/include" "${ALLAN_SOURCE_DIR}/include/allan/*.hpp")
file(READ "${ALLAN_SOURCE_DIR}/include/allan/allan.hpp" umbrella)
set(missing "")
foreach(header IN LISTS headers)
  if(NOT header STREQUAL "allan/allan.hpp" AND NOT umbrella MATCHES "#include <${header}>")
    list(APPEND missing "${header}")
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "include/allan/allan.hpp does not include: ${missing}")
endif()
