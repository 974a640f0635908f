#pragma once
/// @file
/// The whole text of a file, gzip'd or not (compiled, target allan::io): for a caller that inspects a
/// file once and then hands the text to a parse_… function (solution_reader.hpp, text_series.hpp).

#include <string>

namespace allan::io {

/// The bytes of a file; gzip'd files are inflated, others passed through. The path `-` reads standard
/// input (gzip'd or not; named "standard input" in errors). Throws parse_error(path) when the file cannot
/// be opened or read.
std::string read_file_text(const std::string& path);

}  // namespace allan::io
