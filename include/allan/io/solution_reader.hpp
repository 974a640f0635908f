#pragma once
/// @file
/// Any supported solution file by name or by content (compiled, target allan::io), and reference
/// coordinates from a station-coordinate file.

#include <allan/io/geodesy.hpp>
#include <allan/io/solution.hpp>

#include <optional>
#include <string>

namespace allan::io {

/// What a caller knows that a solution file may not say.
struct SolutionReadOptions {
    /// UTC date "YYYY-MM-DD" of the first epoch of an NMEA log (NmeaOptions::date); empty: from the file.
    std::string date;
};

/// Reads a solution file. `format`: "auto" (from the content: RTKLIB's column titles, the PBO header, UBX
/// frames with a correct checksum, NMEA GGA/GNS sentences; a file with UBX position frames is read as UBX
/// even when it also holds NMEA), "rtklib" (RTKLIB, position form from its header), "rtklib-llh",
/// "rtklib-xyz", "rtklib-enu", "nmea", "ubx", "pbo", or "table:KIND:T,A,B,C" — a plain table whose
/// 1-based column T is the time [s] and A, B, C the position, KIND "llh" (deg, deg, m), "xyz" (ECEF m) or
/// "enu" (m). Throws parse_error (file:line:column) for bad content, invalid_argument for a bad format name
/// or option.
SolutionFile read_solution(const std::string& path, const std::string& format = "auto",
                           const SolutionReadOptions& options = {});

/// Whether a file's text looks like a solution file that read_solution(path, "auto") recognises.
bool looks_like_solution(const std::string& text);

/// looks_like_solution of the file's text (.gz read as is); throws parse_error if it cannot be read.
bool is_solution_file(const std::string& path);

/// read_solution(path, "auto") when the file looks like a solution file, nothing otherwise; the file is
/// read once.
std::optional<SolutionFile> read_solution_if_recognised(const std::string& path, const SolutionReadOptions& options = {});

/// As read_solution_if_recognised, on a file's text already in memory (read_file_text); `source` names it in
/// errors. Lets a caller that falls back to parse_text_series read the file once.
std::optional<SolutionFile> parse_solution_if_recognised(const std::string& text, const std::string& source,
                                                         const SolutionReadOptions& options = {});

/// Reference coordinates from a station-coordinate file: a GSI F-format file (the row of the UTC date of
/// `time`, seconds since 1980-01-06) or a PBO .pos file (its NEU reference position).
Geodetic read_reference_file(const std::string& path, double time);

}  // namespace allan::io
