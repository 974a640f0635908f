#pragma once
/// @file
/// Reader for RTKLIB solution files (`.pos`, compiled, target allan::io): the llh (degrees or d°m's"),
/// xyz-ecef and e/n/u-baseline forms that RTKLIB's outsol writes (src/solution.c, 2.4.3), with calendar
/// or GPS week/TOW time, any one-character separator, CRLF or LF, gzip'd or not. Every problem is a
/// parse_error naming file:line:column.
///
/// What is read, per data row: the time, the position (SolutionEpoch a, b, c as SolutionFile::kind
/// says), Q, ns and the six sd columns in the file's order. age and ratio, and the nine optional
/// velocity columns, are checked to be numbers and otherwise ignored. `%` lines are comments; blank
/// lines are skipped. Epochs keep the file's order; nothing is sorted, gridded or dropped.
///
/// Header:
/// - The column-title line (`%  GPST  latitude(deg) ...`) gives the format, as RTKLIB's decode_solopt
///   finds it (substrings `x-ecef(m)`, `latitude(d'")`, `latitude(deg)`, `e-baseline(m)`), the
///   separator (the character after that title; blanks mean "runs of spaces or tabs"), and the time
///   system (its first word: GPST, UTC or JST). Without one the time system is GPST.
/// - `% ref pos :` gives SolutionFile::reference_geodetic. It is read as a sequence of numbers, so
///   RTKLIB 2.4.3 b8's run-together `40.086179918-105.206044414 1575.6355` is read as three: three
///   numbers are latitude, longitude, height, unless they lie more than 1000 km from the Earth's centre
///   as x, y, z would, when they are taken as WGS84 ECEF x, y, z [m] (what RTKLIB writes for xyz files)
///   and converted to geodetic; seven numbers are d m s, d m s, height. Anything else is a parse_error.
///
/// Time: SolutionEpoch::time is seconds since 1980-01-06 00:00:00 on the file's own clock (GPST, UTC or
/// JST, no conversion between them): seconds_since_gps_epoch of `yyyy/mm/dd hh:mm:ss.sss`, or
/// week·604800 + tow of `week tow` (week 0..3000 and 0 <= tow < 604800 as RTKLIB accepts). Each row's
/// time form is taken from the row itself (a `/` in its first field means calendar). Calendar fields
/// are range-checked (year 1980..2099, a real day of the month, hh 0..23, mm 0..59, 0 <= ss < 60).
///
/// Checks: latitude within ±90°, longitude within -180°..360°, d'" minutes 0..59 and seconds
/// 0..<60 (the sign is the degrees field's, so `  -0 30 00.00000` is -0.5°), Q an integer 0..7, ns an
/// integer 0..255, every number finite. A row must have exactly the fields RTKLIB writes after the
/// time: 13 (17 for d'"), or 22 (26) with the velocity columns.

#include <allan/io/solution.hpp>

#include <string>

namespace allan::io {

/// Which RTKLIB position form a file holds; `detect` reads it from the column-title line.
enum class RtklibFormat {
    detect,  ///< from the header's column titles; a parse_error if the header names no known form
    llh,     ///< latitude/longitude [deg] (or d m s, told apart by the number of fields) and height [m]
    xyz,     ///< WGS84 ECEF x, y, z [m]
    enu,     ///< east, north, up baseline [m] from the base (the `ref pos`)
};

/// Reads an RTKLIB `.pos` file, gzip'd or not. `format` other than `detect` names the form of a file
/// without column titles; a title line present must agree with it (a parse_error naming both otherwise:
/// degrees read as metres are no override) and still gives the separator and the time system.
/// SolutionFile::format is "rtklib-llh", "rtklib-xyz" or "rtklib-enu".
/// @throws allan::parse_error for a file that cannot be read, binary content, a header naming no known
///         format (when detecting), a truncated row, a garbled or out-of-range field, no solution epochs.
SolutionFile read_rtklib_pos(const std::string& path, RtklibFormat format = RtklibFormat::detect);

/// As read_rtklib_pos, from text already in memory; `source` names it in error messages and in
/// SolutionFile::path.
SolutionFile parse_rtklib_pos(const std::string& text, const std::string& source,
                              RtklibFormat format = RtklibFormat::detect);

}  // namespace allan::io
