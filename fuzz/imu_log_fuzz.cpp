// libFuzzer harness for the IMU log reader (it reads a path: the bytes go to a scratch file first): any
// bytes either give a log or throw allan::error.
#include <allan/error.hpp>
#include <allan/io/imu_log.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::string path = "/tmp/allan_imu_fuzz_" + std::to_string(getpid()) + ".csv";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        const allan::io::ImuLog log = allan::io::read_imu_log(path);
        (void)log;
    } catch (const allan::error&) {
    }
    return 0;
}
