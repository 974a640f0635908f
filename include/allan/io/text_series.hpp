#pragma once
/// @file
/// Reader for plain text series (compiled, target allan::io): one value per line, or columns separated
/// by whitespace or commas; `#` and `%` start comments; `nan` marks a missing sample; `.gz` is read
/// transparently, and the path `-` is standard input (gzip'd or not). Lines may end in LF, CRLF or CR
/// alone (old Mac files); a UTF-8 byte-order mark at the start is skipped. Every problem is a parse_error
/// naming file:line:column, with a bad token quoted to at most 60 characters (non-printable bytes as \xNN).
///
/// Decimal commas: a line without a '.' whose commas all sit between two digits, one per blank-separated
/// token (`1,288185`, `1,2;3,4`), is refused with a hint, since `1,288185` would otherwise be read as the
/// columns 1 and 288185. With TextFormat::decimal_comma the comma is the decimal mark and columns are
/// separated by blanks or by one ';' (with optional blanks); a '.' is then refused. (A file of integer
/// columns separated by commas alone, `12,15`, looks the same: write a blank after each comma.)
///
/// Values are refused when they cannot be analysed in double precision: infinities, and |v| above
/// √DBL_MAX ≈ 1.34e154, whose squares (every variance) overflow. Binary input (a NUL byte, or more than
/// 10 % of the first 64 KiB outside text) is refused as such without echoing its bytes.
///
/// Speed and memory: a file is read 16 MiB at a time (read(2), or zlib for .gz and standard input) and
/// parsed with std::from_chars in 1 MiB blocks cut after a line end, on allan::threads() threads; nothing is
/// held per line, and the values go straight into their vectors (a plain file's size bounds the rows, so
/// they are reserved once). Results and errors do not depend on the thread count; an error is the first of
/// the input in this order: a NUL byte, a binary start, the first bad row.

#include <Eigen/Core>

#include <cstdint>
#include <istream>
#include <string>
#include <vector>

namespace allan::io {

/// The selected columns of a text file, each a series of equal length.
struct TextSeries {
    std::vector<int> columns;               ///< the 1-based column numbers read
    std::vector<Eigen::VectorXd> values;    ///< values[j] holds column columns[j], one entry per data row
    std::int64_t rows = 0;                  ///< data rows read
    /// A line (in a comment, or in a column not read) holds text a solution-file detector looks for ('$',
    /// '(', "Reference position", a UBX sync byte): a caller that tells solution files from series
    /// (solution_reader.hpp's looks_like_solution) checks the whole text of such a file first.
    bool maybe_solution = false;
};

/// How the numbers of a text series are written.
struct TextFormat {
    bool decimal_comma = false;  ///< ',' is the decimal mark; columns are separated by blanks or ';'
};

/// The largest |value| a series may hold: √DBL_MAX, beyond which a value's square overflows.
double largest_series_value();

/// Reads the `columns` (counting from 1; default: the first) of a text file, gzip'd or not; `-` is
/// standard input. Columns not selected are not parsed, so a time stamp or a label may sit beside the numbers.
/// Throws parse_error (file cannot be read, binary data, a non-number, an infinity or a value above
/// largest_series_value() in a selected column, a decimal comma without TextFormat::decimal_comma, a row
/// too short, an empty field between separators, no data rows) and invalid_argument (bad column list).
TextSeries read_text_series(const std::string& path, const std::vector<int>& columns = {1}, const TextFormat& format = {});

/// As read_text_series, from text already in memory; `source` names it in error messages ("-": standard input).
TextSeries parse_text_series(const std::string& text, const std::string& source,
                             const std::vector<int>& columns = {1}, const TextFormat& format = {});

}  // namespace allan::io
