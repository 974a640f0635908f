#pragma once
/// @file
/// Reader for NMEA 0183 position logs as receivers write them (compiled, target allan::io): one epoch per
/// GGA or GNS sentence, the date from the RMC or ZDA sentences (or given), positions geodetic (latitude,
/// longitude [deg], ellipsoidal height [m]) and times UTC. `.gz` is read transparently.
///
/// Rules (what the reader decides, so that nothing is dropped silently; every reason for passing over
/// something is counted in SolutionFile::skip_counts, and those that could have been a position also in
/// SolutionFile::skipped):
/// - Sentences (`$` or `!` and an address character, up to `*hh` or the end of the line) are found
///   anywhere in the bytes, also after binary bytes on the same line. Passed over and counted: comment
///   lines (first non-blank byte `#`), other text, binary data (a NUL byte is not an error), and u-blox
///   UBX frames (sync 0xB5 0x62, checked by their checksum) that a u-blox log interleaves with NMEA.
/// - Any talker is accepted (`$GP`, `$GN`, `$GL`, `$GA`, `$GB`, `$BD`, `$GQ`, `$QZ`, ...); sentences other
///   than GGA, GNS, RMC and ZDA (GSA, GSV, VTG, proprietary `$P...`, encapsulated `!...`) are counted as
///   "other sentences", unread.
/// - A sentence whose `*hh` checksum (XOR of the bytes between `$` and `*`) is wrong, or is not two hex
///   digits, is skipped: checksums exist to catch corrupted lines. A sentence without `*hh` is read as it
///   stands when it reaches the end of its line (NMEA 0183 allows it, and some loggers strip it), and
///   skipped as truncated when binary bytes or another sentence cut it off.
/// - A GGA with quality 0, or a GNS whose mode indicators are all `N`, has no position: skipped.
///   A GNS's quality is the GGA code of its best mode indicator (R 4 RTK fixed, F 5 float, P 3 precise,
///   D 2 differential, A 1 autonomous, E 6 dead reckoning, M 7 manual, S 8 simulator).
/// - A position sentence with the same time as the epoch before it (GGA and GNS of one epoch, or two
///   talkers) is skipped: the first is kept.
/// - Dates: each epoch's date comes from the RMC (field ddmmyy; yy 80–99 → 19yy, 00–79 → 20yy) and ZDA
///   (dd, mm, yyyy) sentences. The latest dated sentence's date is used, moved by one day when the two
///   times of day are more than 12 h apart (midnight rollover, either order). Epochs before the first
///   dated sentence take their date from it in the same way. An RMC with status `V` (void) and an empty
///   date, or a ZDA with empty fields, gives no date. With NmeaOptions::date, the first epoch is on that
///   day and each later one on the day of the one before it, moved across midnight in the same way; the
///   file's RMC/ZDA dates are then not read (a receiver's dates can be wrong, e.g. after a GPS week
///   rollover). No date at all is a parse_error at the first epoch.
/// - SolutionEpoch::time = seconds since 1980-01-06 00:00:00 on the UTC calendar (no leap seconds:
///   add the GPS−UTC offset, 18 s since 2017, to get GPST); quality = GGA quality (1 GPS, 2 DGPS,
///   3 PPS/PPP, 4 RTK fixed, 5 RTK float, 6 dead reckoning, 7 manual, 8 simulator); satellites = the
///   satellites in use (0 when empty); height = altitude (MSL) + geoid separation. An empty geoid
///   separation means that the altitude is the ellipsoidal height (what receivers that leave it empty
///   write): SolutionFile::notes says so once.
/// Every other problem is a parse_error at file:line:column (lines counted by '\n' bytes): a GGA, GNS,
/// RMC or ZDA with too few fields or a garbled number, time, date, hemisphere, mode or unit; no GGA or
/// GNS with a fix. NmeaOptions::date not a date is an invalid_argument.

#include <allan/io/solution.hpp>

#include <string>

namespace allan::io {

/// What the caller knows that the file may not say.
struct NmeaOptions {
    /// UTC date "YYYY-MM-DD" of the first epoch, for logs without RMC or ZDA dates; when given, the file's
    /// own dates are not read. Empty: dates from the file.
    std::string date;
};

/// Reads an NMEA 0183 log (gzip'd or not); format "nmea", kind geodetic, time_system utc.
/// Throws parse_error as the file comment above says.
SolutionFile read_nmea(const std::string& path, const NmeaOptions& options = {});

/// As read_nmea, from text already in memory; `source` names it in error messages and in SolutionFile::path.
SolutionFile parse_nmea(const std::string& text, const std::string& source, const NmeaOptions& options = {});

}  // namespace allan::io
