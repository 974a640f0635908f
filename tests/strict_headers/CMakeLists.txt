# The public headers under a consumer's strictest warnings, included with a plain -I (Eigen as a system
# header, as its imported target gives it): strict_consumer.cpp must compile without a warning, with the
# C++ compiler of the build and, when installed, with clang++.
set(allan_strict_flags -std=c++17 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Werror -fsyntax-only)
get_target_property(allan_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(allan_strict_compilers ${CMAKE_CXX_COMPILER})
find_program(ALLAN_CLANGXX clang++)
if(ALLAN_CLANGXX AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  list(APPEND allan_strict_compilers ${ALLAN_CLANGXX})
endif()
foreach(allan_compiler IN LISTS allan_strict_compilers)
  get_filename_component(allan_compiler_name ${allan_compiler} NAME)
  add_test(NAME strict_headers_${allan_compiler_name}
           COMMAND ${allan_compiler} ${allan_strict_flags} -I${PROJECT_SOURCE_DIR}/include -I${ALLAN_GENERATED_INCLUDE_DIR}
                   -isystem ${allan_eigen_include}
                   ${CMAKE_CURRENT_SOURCE_DIR}/strict_consumer.cpp)
endforeach()
