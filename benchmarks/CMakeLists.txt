find_package(benchmark REQUIRED)

# One Google Benchmark program per module: NAME_benchmark.cpp.
function(allan_add_benchmark name)
  add_executable(${name}_benchmark ${name}_benchmark.cpp)
  target_link_libraries(${name}_benchmark PRIVATE allan::allan Boost::headers benchmark::benchmark)
  allan_target_warnings(${name}_benchmark)
endfunction()

allan_add_benchmark(variance)
allan_add_benchmark(simulate)
allan_add_benchmark(fit)
allan_add_benchmark(psd)
allan_add_benchmark(theo)
allan_add_benchmark(time_error)
allan_add_benchmark(online)
if(TARGET allan_cli)
  target_compile_definitions(online_benchmark PRIVATE ALLAN_EXECUTABLE="$<TARGET_FILE:allan_cli>")
  add_dependencies(online_benchmark allan_cli)
endif()
# The series readers (compiled: allan::io).
allan_add_benchmark(io)
target_link_libraries(io_benchmark PRIVATE allan::io)

# The references of benchmarks/README.md (numpy, mawk), timed in the same run: the bench preset builds it.
if(TARGET allan_cli)
  add_custom_target(bench_references
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/references.sh" "$<TARGET_FILE:allan_cli>" "${CMAKE_CURRENT_BINARY_DIR}/reference_data"
    DEPENDS allan_cli USES_TERMINAL)
endif()
