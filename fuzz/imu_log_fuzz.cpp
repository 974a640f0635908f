// libFuzzer harness for the IMU log reader: any bytes either give a log or throw allan::error.
#include <allan/error.hpp>
#include <allan/io/imu_log.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const allan::io::ImuLog log = allan::io::parse_imu_log(text, "fuzz.csv");
        (void)log;
    } catch (const allan::error&) {
    }
    return 0;
}
