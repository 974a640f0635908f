#pragma once
/// @file
/// Reader for u-blox UBX binary logs (compiled, target allan::io): one epoch per navigation epoch (the
/// NAV frames that share an iTOW), positions from the most precise NAV message present, times GPST.
/// `.gz` is read transparently. Field layouts: u-blox 8 / u-blox M8 Receiver Description, Including
/// Protocol Specification (UBX-13003221), and the u-blox F9 HPG Interface Description (UBX-NAV-HPPOS*).
///
/// Rules (every reason for passing over something is counted in SolutionFile::skip_counts, and those
/// that could have been a position also in SolutionFile::skipped):
/// - Frames: sync 0xB5 0x62, class, id, little-endian payload length, payload, 8-bit Fletcher checksum
///   CK_A, CK_B over class..payload. A frame with a wrong checksum, or one cut off by the end of the
///   file, is skipped and the scan resumes after its sync bytes. Bytes between frames (NMEA sentences,
///   other data) and frames of other messages are counted and passed over. A file that also holds NMEA
///   GGA/GNS sentences is read from its UBX positions, and SolutionFile::notes says so.
/// - Positions, most precise first: NAV-HPPOSLLH (0x01 0x14; 1e-9 deg, 0.1 mm), NAV-HPPOSECEF (0x01 0x13;
///   0.1 mm), NAV-PVT (0x01 0x07; 1e-7 deg, mm), NAV-POSLLH (0x01 0x02; 1e-7 deg, mm), NAV-SOL (0x01 0x06;
///   cm), NAV-POSECEF (0x01 0x01; cm). A high-precision frame flagged invalid (invalidLlh, invalidEcef; for
///   NAV-PVT flags3.invalidLlh) gives no position. The file's kind is that of the most precise message
///   present (geodetic: latitude, longitude [deg], ellipsoidal height [m]; ECEF: x, y, z [m]); an epoch
///   whose best position is of the other kind is converted (WGS84). SolutionFile::format names that
///   message ("ubx-nav-hpposllh", ...), and a note counts the epochs that had only a less precise one.
/// - Quality, as RTKLIB's Q, from NAV-PVT (else NAV-SOL) of the epoch: carrSoln 2 (RTK fixed) → 1,
///   carrSoln 1 (float) → 2, diffSoln → 4, any other 2D/3D fix → 5. An epoch whose gnssFixOK (gpsFixOK)
///   flag is 0, or whose fix type is not 2D, 3D or GNSS + dead reckoning (no fix, dead reckoning only,
///   time only), is skipped as "epochs without a fix". An epoch without NAV-PVT or NAV-SOL has quality 0.
///   satellites = numSV of NAV-PVT or NAV-SOL (0 without them).
/// - Time: SolutionEpoch::time = week·604800 + iTOW/1000 [s] (GPST). The week comes from the NAV-SOL
///   (wknSet) and NAV-TIMEGPS (weekValid) frames: the latest such frame before the epoch (the first one
///   for epochs before it), moved by one week when the two iTOWs are more than half a week apart (a week
///   rollover between them). Without either, from each NAV-PVT's UTC date and time (validDate and
///   validTime): the week whose start puts iTOW within half a week of that UTC time. GPST − UTC (18 s
///   since 2017) is far below half a week, so no leap-second table is needed. No week at all is a
///   parse_error.
/// - SolutionEpoch::line is the 1-based byte offset of the epoch's first position frame.
/// Every other problem is a parse_error: a position frame shorter than its message, a latitude beyond
/// ±90° or a longitude beyond ±180° in an epoch with a fix, no position frame, no epoch with a fix.

#include <allan/io/solution.hpp>

#include <string>
#include <string_view>

namespace allan::io {

/// Reads a UBX log (gzip'd or not); kind geodetic or ecef, time_system gpst. Throws parse_error as the file
/// comment above says.
SolutionFile read_ubx(const std::string& path);

/// As read_ubx, from bytes already in memory; `source` names them in error messages and in SolutionFile::path.
SolutionFile parse_ubx(const std::string& bytes, const std::string& source);

/// Whether the bytes hold a complete UBX frame of a u-blox message class with a correct checksum.
bool has_ubx_frame(std::string_view bytes);

/// Whether the bytes hold a complete UBX position frame (the six above) with a correct checksum.
bool has_ubx_positions(std::string_view bytes);

}  // namespace allan::io
