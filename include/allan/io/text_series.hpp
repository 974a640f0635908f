#pragma once
/// @file
/// Reader for plain text series (compiled, target allan::io): one value per line, or columns separated
/// by whitespace or commas; `#` and `%` start comments; `nan` marks a missing sample; `.gz` is read
/// transparently, and the path `-` is standard input (gzip'd or not). Lines may end in LF, CRLF or CR
/// alone (old Mac files); a UTF-8 byte-order mark at the start is skipped. Every problem is a parse_error
/// naming file:line:column, with a bad token quoted to at most 60 characters (non-printable bytes as `\xNN`).
///
/// Decimal commas: a line without a '.' whose commas all sit between two digits, one per blank-separated
/// token (`1,288185`, `1,2;3,4`), is refused with a hint, since `1,288185` would otherwise be read as the
/// columns 1 and 288185. With TextFormat::decimal_comma the comma is the decimal mark and columns are
/// separated by blanks or by one ';' (with optional blanks); a '.' is then refused. (A file of integer
/// columns separated by commas alone, `12,15`, looks the same: write a blank after each comma, or give the
/// file a header line whose names are separated by commas, which says that commas separate its columns.)
///
/// Header and named columns: the first non-blank, non-comment line (after TextFormat::skip_rows) is a header
/// when none of its fields is a number (a field counts as one when it parses as one, `nan` included, or
/// begins like one: a digit, or a sign or '.' and a digit); it is not data. When columns are asked for by
/// name and there is no such line, the header is the last comment line before the first data row whose
/// fields, after its '#' or '%', are as many as that row's (EuRoC's `#timestamp [ns],w_RS_S_x [rad s^-1],…`,
/// `rostopic echo -p`'s `%time,field.header.seq,…`). A header's fields are split at the separator (',', or
/// ';' with decimal_comma) when it holds one, else at blanks, and trimmed. A name matches a field exactly,
/// or the field without a trailing unit in brackets (`w_RS_S_x [rad s^-1]` matches `w_RS_S_x`). A header
/// costs one line of serial parsing; a text line after the first data row is an error, as any bad row.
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
#include <initializer_list>
#include <istream>
#include <string>
#include <vector>

namespace allan::io {

/// The selected columns of a text file, each a series of equal length.
struct TextSeries {
    std::vector<int> columns;               ///< the 1-based column numbers read (also when asked for by name)
    /// The header's fields of the columns read, as written (`w_RS_S_x [rad s^-1]`); empty when the file has no
    /// header line (a comment header is looked for only when names are asked for); "" for a column past the
    /// header's last field.
    std::vector<std::string> names;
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
    /// Lines to ignore at the start of the input, whatever they hold (a logger's preamble such as `Fs,100`),
    /// counted before comments, headers and data; errors keep the file's line numbers. Must be >= 0.
    std::int64_t skip_rows = 0;
};

/// The largest |value| a series may hold: √DBL_MAX, beyond which a value's square overflows.
double largest_series_value();

/// Reads the `columns` (counting from 1; default: the first) of a text file, gzip'd or not; `-` is
/// standard input. Columns not selected are not parsed, so a time stamp or a label may sit beside the numbers.
/// Throws parse_error (file cannot be read, binary data, a non-number, an infinity or a value above
/// largest_series_value() in a selected column, a decimal comma without TextFormat::decimal_comma, a row
/// too short, an empty field between separators, no data rows) and invalid_argument (bad column list,
/// negative TextFormat::skip_rows).
TextSeries read_text_series(const std::string& path, const std::vector<int>& columns = {1}, const TextFormat& format = {});

/// Reads the columns whose header fields match `names` (see the file comment), in the order asked. Throws as
/// the numbered form, and parse_error naming the header's file:line and listing its fields for a name that
/// matches no field or several, or file:line of the first data row when there is no header; invalid_argument
/// for an empty list, an empty name, or two names of one column.
TextSeries read_text_series(const std::string& path, const std::vector<std::string>& names, const TextFormat& format = {});

/// As read_text_series, from text already in memory; `source` names it in error messages ("-": standard input).
TextSeries parse_text_series(const std::string& text, const std::string& source,
                             const std::vector<int>& columns = {1}, const TextFormat& format = {});

/// As read_text_series by names, from text already in memory.
TextSeries parse_text_series(const std::string& text, const std::string& source, const std::vector<std::string>& names,
                             const TextFormat& format = {});

/// A braced list of numbers (`{2, 3}`, or `{}`) picks the numbered form, not the named one.
inline TextSeries read_text_series(const std::string& path, std::initializer_list<int> columns, const TextFormat& format = {}) {
    return read_text_series(path, std::vector<int>(columns), format);
}
inline TextSeries parse_text_series(const std::string& text, const std::string& source, std::initializer_list<int> columns,
                                    const TextFormat& format = {}) {
    return parse_text_series(text, source, std::vector<int>(columns), format);
}

}  // namespace allan::io
