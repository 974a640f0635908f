#pragma once
// Builds u-blox UBX frames for the tests, independently of the library: a payload written field by field
// (little-endian) and the frame around it with its 8-bit Fletcher checksum.

#include <cstddef>
#include <cstdint>
#include <string>

namespace allan::test {

/// A payload of `size` zero bytes whose fields are set by offset, little-endian.
class UbxPayload {
public:
    explicit UbxPayload(std::size_t size) : bytes_(size, '\0') {}
    UbxPayload& u1(std::size_t at, unsigned v) { return put(at, v, 1); }
    UbxPayload& u2(std::size_t at, unsigned v) { return put(at, v, 2); }
    UbxPayload& u4(std::size_t at, std::uint32_t v) { return put(at, v, 4); }
    UbxPayload& i1(std::size_t at, int v) { return put(at, static_cast<std::uint8_t>(static_cast<std::int8_t>(v)), 1); }
    UbxPayload& i2(std::size_t at, int v) { return put(at, static_cast<std::uint16_t>(static_cast<std::int16_t>(v)), 2); }
    UbxPayload& i4(std::size_t at, std::int32_t v) { return put(at, static_cast<std::uint32_t>(v), 4); }
    const std::string& bytes() const { return bytes_; }

private:
    UbxPayload& put(std::size_t at, std::uint32_t v, std::size_t n) {
        for (std::size_t k = 0; k < n; ++k) bytes_.at(at + k) = static_cast<char>((v >> (8 * k)) & 0xFFu);
        return *this;
    }
    std::string bytes_;
};

/// 0xB5 0x62, class, id, length (little-endian), payload, CK_A, CK_B: CK_A += byte, CK_B += CK_A (mod 256)
/// over class..payload (u-blox M8 Receiver Description, UBX-13003221, "UBX Checksum").
inline std::string ubx_frame(unsigned cls, unsigned id, const std::string& payload) {
    std::string f = "\xB5\x62";
    f += static_cast<char>(cls);
    f += static_cast<char>(id);
    f += static_cast<char>(payload.size() & 0xFFu);
    f += static_cast<char>((payload.size() >> 8) & 0xFFu);
    f += payload;
    unsigned a = 0, b = 0;
    for (std::size_t i = 2; i < f.size(); ++i) {
        a = (a + static_cast<unsigned char>(f[i])) & 0xFFu;
        b = (b + a) & 0xFFu;
    }
    f += static_cast<char>(a);
    f += static_cast<char>(b);
    return f;
}

}  // namespace allan::test
