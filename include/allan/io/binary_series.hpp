#pragma once
/// @file
/// Binary series (compiled, target allan::io): raw little-endian float32/float64 files (`.f32`, `.f64`:
/// one column of samples, nothing else) and NumPy `.npy` files (format 1.0, 2.0 or 3.0; a 1-D array, or a
/// 2-D one whose columns are series; dtype float32 or float64, little-endian ('<', or '|'/'=' on a
/// little-endian machine); C or Fortran order). Files are memory-mapped (MAP_PRIVATE, read sequentially)
/// and their pages let go as they are copied, so reading holds about one copy of the data.
/// NaN marks a missing sample, as in a text series; infinities and |v| above largest_series_value() are
/// refused. Every problem is a parse_error naming the file and the byte offset: "x.f64: 12345 bytes is
/// not a multiple of 8", "x.npy: header: dtype '<i4' is not float32/float64".
/// NumPy's format: https://numpy.org/doc/stable/reference/generated/numpy.lib.format.html

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace allan::io {

/// How a series file is written.
enum class SeriesFormat {
    text,  ///< text_series.hpp
    f32,   ///< raw little-endian IEEE float32
    f64,   ///< raw little-endian IEEE float64
    npy,   ///< NumPy .npy
};

/// "text", "f32", "f64", "npy".
const char* to_string(SeriesFormat format);

/// The format a name gives ("text", "f32", "f64", "npy"); throws invalid_argument for another name.
SeriesFormat parse_series_format(const std::string& name);

/// The format a path's extension names: `.f32`, `.f64`, `.npy` (in any case); text for any other.
SeriesFormat format_from_extension(const std::string& path);

/// The selected columns of a binary file, each a series of equal length.
struct BinarySeries {
    std::vector<int> columns;             ///< the 1-based column numbers read
    std::vector<Eigen::VectorXd> values;  ///< values[j] holds column columns[j], converted to double
    std::int64_t rows = 0;                ///< samples per column
};

/// Reads the `columns` (counting from 1; a raw file and a 1-D array have column 1 only) of a binary file
/// in `format` (f32, f64 or npy); `-` is standard input. Throws parse_error (cannot be read, a bad header, a
/// size that does not fit, an infinite or too large value, no samples) and invalid_argument (a bad column
/// list, format text).
BinarySeries read_binary_series(const std::string& path, SeriesFormat format, const std::vector<int>& columns = {1});

/// One float64 column of a mapped binary file, read in place: no copy of the samples. Copies share the
/// mapping, which lasts while any of them does.
class MappedColumn {
public:
    const double* data() const { return data_; }
    std::int64_t rows() const { return rows_; }
    Eigen::Map<const Eigen::VectorXd> values() const { return {data_, static_cast<Eigen::Index>(rows_)}; }

private:
    friend std::optional<std::vector<MappedColumn>> map_binary_columns(const std::string&, SeriesFormat, const std::vector<int>&);
    std::shared_ptr<const void> file_;
    const double* data_ = nullptr;
    std::int64_t rows_ = 0;
};

/// The `columns` of a binary file in place, when they can be read so: a regular file of little-endian
/// float64 whose columns are contiguous (a `.f64`, a 1-D or Fortran-order `.npy` of '<f8'), on a
/// little-endian machine. Checks every value as read_binary_series does and throws the same errors; returns
/// no value when the columns cannot be read in place (float32, a C-order 2-D array, standard input), and
/// read_binary_series then copies them. Reading in place saves a copy of the data, and its fresh pages.
std::optional<std::vector<MappedColumn>> map_binary_columns(const std::string& path, SeriesFormat format,
                                                            const std::vector<int>& columns = {1});

/// As read_binary_series, from bytes in memory; `source` names them in errors ("-": standard input).
BinarySeries parse_binary_series(std::string_view bytes, const std::string& source, SeriesFormat format,
                                 const std::vector<int>& columns = {1});

/// The header of a .npy file (format 1.0, padded to a multiple of 64 bytes) of a little-endian float64
/// (`format` f64) or float32 (f32) array in C order: 1-D of `rows` when `columns` is 0, else rows × columns.
std::string npy_header(std::int64_t rows, SeriesFormat format, std::int64_t columns = 0);

/// The little-endian bytes of `values` as float64 (`format` f64) or float32 (f32), appended to `out`.
void append_binary_values(std::string& out, const double* values, std::size_t count, SeriesFormat format);

/// Writes `values` to `path` as a raw .f32/.f64 file or a 1-D float64 .npy (`format` f32, f64, npy), whole
/// or not at all (output_file.hpp). Throws invalid_argument (format text, a file that cannot be written).
void write_binary_series(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& values, SeriesFormat format);

/// write_binary_series(path, values, SeriesFormat::npy).
void write_npy(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& values);

}  // namespace allan::io
