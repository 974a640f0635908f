add_executable(overlapping_adev overlapping_adev.cpp)
target_link_libraries(overlapping_adev PRIVATE allan::allan allan::io)
allan_target_warnings(overlapping_adev)
allan_target_sanitizers(overlapping_adev)

add_executable(paper_fig5 paper_fig5.cpp)
target_link_libraries(paper_fig5 PRIVATE allan::allan)
allan_target_warnings(paper_fig5)
allan_target_sanitizers(paper_fig5)

add_executable(kalman_consistency kalman_consistency.cpp)
target_link_libraries(kalman_consistency PRIVATE allan::allan Boost::headers)  # boost/math: the chi-square bounds
allan_target_warnings(kalman_consistency)
allan_target_sanitizers(kalman_consistency)

# The README's "Using the library" as a program: solution file → Allan curve → model → filter states.
add_executable(solution_to_filter solution_to_filter.cpp)
target_link_libraries(solution_to_filter PRIVATE allan::allan allan::io)
target_compile_definitions(solution_to_filter PRIVATE
  ALLAN_EXAMPLE_SOLUTION="${PROJECT_SOURCE_DIR}/examples/data/madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos")
allan_target_warnings(solution_to_filter)
allan_target_sanitizers(solution_to_filter)
if(BUILD_TESTING)
  add_test(NAME example_solution_to_filter COMMAND solution_to_filter)
  set_tests_properties(example_solution_to_filter PROPERTIES PASS_REGULAR_EXPRESSION "gm tc = .* filter states, R = ")
endif()
