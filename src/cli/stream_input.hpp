#pragma once
// `allan dev --stream`: one column of a series read in blocks, never held whole — a text file (1 MiB
// reads), standard input (`-`), or a raw little-endian .f64/.f32 file (by extension, or `format` f64/f32):
// a regular file memory-mapped 8 MiB at a time and handed on in place (.f64) in blocks of 16384 values,
// a pipe read in 1 MiB blocks.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace allan::cli {

/// Receives each block of values in order (NaN: a missing sample).
using BlockSink = std::function<void(const double* values, std::size_t count)>;

/// Reads column `column` (from 1; text only) of `path` and hands it on in blocks; returns the values read.
/// Text: one value per line or columns separated by blanks or one comma; `#` and `%` start comments; `nan`
/// is a missing sample; LF or CRLF line ends (no .gz, no decimal comma: use `allan dev` without --stream).
/// `format`: "" (by extension: .f64, .f32, else text), "text", "f64" or "f32".
/// Throws allan::parse_error naming file:line:column for a bad value, and allan::error for a file that
/// cannot be read, a raw file whose size is not a whole number of values, or no values.
std::int64_t stream_series(const std::string& path, int column, const std::string& format, const BlockSink& sink);

}  // namespace allan::cli
