# libFuzzer harnesses of the readers (clang; the fuzz preset). Each runs a fixed time in CI (.ci/run)
# on the bundled data as seed corpus; any crash, leak or sanitizer report fails it.
foreach(reader IN ITEMS rtklib_pos nmea pbo_pos ubx imu_log)
  add_executable(${reader}_fuzz ${reader}_fuzz.cpp)
  target_link_libraries(${reader}_fuzz PRIVATE allan::io)
  target_compile_options(${reader}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${reader}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
