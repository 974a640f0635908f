#pragma once
// NMEA sentences for tests, with their checksum (NMEA 0183: the XOR of the bytes between '$' and '*').

#include <cstdio>
#include <string>

namespace allan::test {

/// "$" + body + "*hh".
inline std::string nmea_sentence(const std::string& body) {
    unsigned sum = 0;
    for (char c : body) sum ^= static_cast<unsigned char>(c);
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02X", sum);
    return "$" + body + "*" + hex;
}

/// The sentence as a receiver writes a line of it: "$" + body + "*hh" + CRLF.
inline std::string nmea_line(const std::string& body) { return nmea_sentence(body) + "\r\n"; }

}  // namespace allan::test
