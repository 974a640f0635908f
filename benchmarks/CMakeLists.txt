find_package(benchmark REQUIRED)

add_executable(variance_benchmark variance_benchmark.cpp)
target_link_libraries(variance_benchmark PRIVATE allan::allan benchmark::benchmark)
allan_target_warnings(variance_benchmark)

add_executable(simulate_benchmark simulate_benchmark.cpp)
target_link_libraries(simulate_benchmark PRIVATE allan::allan benchmark::benchmark)
allan_target_warnings(simulate_benchmark)

add_executable(fit_benchmark fit_benchmark.cpp)
target_link_libraries(fit_benchmark PRIVATE allan::allan benchmark::benchmark)
allan_target_warnings(fit_benchmark)

add_executable(psd_benchmark psd_benchmark.cpp)
target_link_libraries(psd_benchmark PRIVATE allan::allan benchmark::benchmark)
allan_target_warnings(psd_benchmark)
