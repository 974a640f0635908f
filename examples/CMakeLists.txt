add_executable(overlapping_adev overlapping_adev.cpp)
target_link_libraries(overlapping_adev PRIVATE allan::allan allan::io)
allan_target_warnings(overlapping_adev)
allan_target_sanitizers(overlapping_adev)

add_executable(paper_fig5 paper_fig5.cpp)
target_link_libraries(paper_fig5 PRIVATE allan::allan)
allan_target_warnings(paper_fig5)
allan_target_sanitizers(paper_fig5)

add_executable(kalman_consistency kalman_consistency.cpp)
target_link_libraries(kalman_consistency PRIVATE allan::allan)
allan_target_warnings(kalman_consistency)
allan_target_sanitizers(kalman_consistency)
