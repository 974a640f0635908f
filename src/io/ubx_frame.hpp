#pragma once
// Internal to allan::io: the framing of u-blox UBX binary messages, shared by the UBX reader and the NMEA
// reader (which passes over the UBX frames a u-blox log interleaves with its sentences).
// Frame: 0xB5 0x62, class, id, payload length (2 bytes, little-endian), payload, CK_A, CK_B.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace allan::io::detail {

constexpr std::size_t kUbxOverhead = 8;  // sync (2), class, id, length (2), checksum (2)

inline bool is_ubx_sync(std::string_view text, std::size_t pos) {
    return pos + 1 < text.size() && static_cast<unsigned char>(text[pos]) == 0xB5 &&
           static_cast<unsigned char>(text[pos + 1]) == 0x62;
}

/// The payload length of the frame whose sync is at `pos` (needs pos + 6 <= text.size()).
inline std::size_t ubx_payload_length(std::string_view text, std::size_t pos) {
    return static_cast<std::size_t>(static_cast<unsigned char>(text[pos + 4])) |
           (static_cast<std::size_t>(static_cast<unsigned char>(text[pos + 5])) << 8);
}

/// The 8-bit Fletcher checksum (CK_A, CK_B) over class, id, length and payload of the frame at `pos`:
/// u-blox 8 / u-blox M8 Receiver Description (UBX-13003221), "UBX Checksum".
inline bool ubx_checksum_ok(std::string_view text, std::size_t pos, std::size_t payload_length) {
    unsigned a = 0, b = 0;
    for (std::size_t i = pos + 2; i < pos + 6 + payload_length; ++i) {
        a = (a + static_cast<unsigned char>(text[i])) & 0xFFu;
        b = (b + a) & 0xFFu;
    }
    return static_cast<unsigned char>(text[pos + 6 + payload_length]) == a &&
           static_cast<unsigned char>(text[pos + 7 + payload_length]) == b;
}

/// The whole length of a complete frame with a correct checksum at `pos`, or 0 if there is none.
inline std::size_t ubx_frame_at(std::string_view text, std::size_t pos) {
    if (!is_ubx_sync(text, pos) || pos + kUbxOverhead > text.size()) return 0;
    const std::size_t length = ubx_payload_length(text, pos);
    if (length > text.size() - pos - kUbxOverhead) return 0;
    return ubx_checksum_ok(text, pos, length) ? length + kUbxOverhead : 0;
}

}  // namespace allan::io::detail
