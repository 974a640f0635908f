// libFuzzer harness for the UBX reader: any bytes either parse or throw allan::error.
#include <allan/error.hpp>
#include <allan/io/ubx.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        const allan::io::SolutionFile f = allan::io::parse_ubx(bytes, "fuzz.ubx");
        (void)f;
    } catch (const allan::error&) {
    }
    return 0;
}
