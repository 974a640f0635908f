// The binary series reader and writers (binary_series.hpp): every file here is written byte by byte by the
// test itself (little-endian IEEE bits by shifts, .npy headers as NumPy's format document gives them), and
// read back bit for bit; bad headers and sizes are refused with the file and the byte.

#include <allan/error.hpp>
#include <allan/io/binary_series.hpp>
#include <allan/parallel.hpp>

#include "support/scratch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace {

using allan::io::parse_binary_series;
using allan::io::read_binary_series;
using allan::io::SeriesFormat;

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The little-endian bytes of an IEEE value, by shifts of its bit pattern (not by the library's writer).
template <class Bits, class T>
void put_little(std::string& out, T value) {
    Bits bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (std::size_t k = 0; k < sizeof bits; ++k) out += static_cast<char>((bits >> (8 * k)) & 0xff);
}
void put_f64(std::string& out, double v) { put_little<std::uint64_t>(out, v); }
void put_f32(std::string& out, float v) { put_little<std::uint32_t>(out, v); }

// A .npy file as NumPy's format document describes it: magic, version, header length (2 bytes in 1.0,
// 4 in 2.0 and 3.0), the dict padded with blanks and a '\n' to a multiple of 64 bytes, then the data.
std::string npy(int major, const std::string& dict, const std::string& data) {
    const std::size_t prefix = major == 1 ? 10 : 12;
    std::string header = dict;
    while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::string out = "\x93NUMPY";
    out += static_cast<char>(major);
    out += '\0';
    for (std::size_t k = 0; k < prefix - 8; ++k) out += static_cast<char>((header.size() >> (8 * k)) & 0xff);
    return out + header + data;
}

// Equal bit for bit as doubles, NaN included.
void expect_same(const Eigen::VectorXd& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), static_cast<Eigen::Index>(want.size()));
    for (std::size_t i = 0; i < want.size(); ++i) {
        if (std::isnan(want[i]))
            EXPECT_TRUE(std::isnan(got(static_cast<Eigen::Index>(i)))) << i;
        else
            EXPECT_EQ(got(static_cast<Eigen::Index>(i)), want[i]) << i;
    }
}

std::string error_of(const std::string& bytes, SeriesFormat format, const std::vector<int>& columns = {1}) {
    try {
        parse_binary_series(bytes, "x." + std::string(allan::io::to_string(format)), format, columns);
    } catch (const allan::error& e) {
        return e.what();
    }
    return "";
}

const std::vector<double> kValues = {1.5, -2.25e-7, kNaN, 6.4e6 + 0.125, 0.1, -0.0, 1.34e154, kNaN, 3.0};

TEST(BinarySeries, RawFloat64AndFloat32WithNanGaps) {
    std::string f64, f32;
    for (double v : kValues) {
        put_f64(f64, v);
        put_f32(f32, static_cast<float>(std::abs(v) < 1e38 ? v : 1e38));
    }
    expect_same(parse_binary_series(f64, "x.f64", SeriesFormat::f64).values[0], kValues);
    std::vector<double> as_float;
    for (double v : kValues) as_float.push_back(static_cast<double>(static_cast<float>(std::abs(v) < 1e38 ? v : 1e38)));
    const auto s = parse_binary_series(f32, "x.f32", SeriesFormat::f32);
    EXPECT_EQ(s.rows, static_cast<std::int64_t>(kValues.size()));
    expect_same(s.values[0], as_float);
}

TEST(BinarySeries, FilesAreMappedAndTheFormatFollowsTheExtension) {
    std::string bytes;
    for (double v : kValues) put_f64(bytes, v);
    const std::string path = allan::test::scratch_path("series.F64");
    std::ofstream(path, std::ios::binary) << bytes;
    EXPECT_EQ(allan::io::format_from_extension(path), SeriesFormat::f64);
    EXPECT_EQ(allan::io::format_from_extension("a.npy"), SeriesFormat::npy);
    EXPECT_EQ(allan::io::format_from_extension("a.f32"), SeriesFormat::f32);
    EXPECT_EQ(allan::io::format_from_extension("a.txt"), SeriesFormat::text);
    EXPECT_EQ(allan::io::format_from_extension("dir.f64/a"), SeriesFormat::text);
    expect_same(read_binary_series(path, SeriesFormat::f64).values[0], kValues);
    EXPECT_EQ(allan::io::parse_series_format("npy"), SeriesFormat::npy);
    EXPECT_THROW(allan::io::parse_series_format("csv"), allan::invalid_argument);
    EXPECT_THROW(read_binary_series("/nonexistent/x.f64", SeriesFormat::f64), allan::parse_error);
}

TEST(BinarySeries, NpyOneDimensionalInEveryVersionAndByteOrderMark) {
    std::string f8, f4;
    for (double v : kValues) put_f64(f8, v);
    for (double v : kValues) put_f32(f4, static_cast<float>(std::abs(v) < 1e38 ? v : 0.5));
    const std::string shape = std::to_string(kValues.size());
    for (int major : {1, 2, 3})
        for (const char* order : {"<", "|", "="}) {
            const std::string dict = std::string("{'descr': '") + order + "f8', 'fortran_order': False, 'shape': (" + shape + ",), }";
            const auto s = parse_binary_series(npy(major, dict, f8), "x.npy", SeriesFormat::npy);
            expect_same(s.values[0], kValues);
        }
    // Double quotes, no trailing comma, another key order: still a Python dict literal.
    const auto s = parse_binary_series(npy(1, "{\"shape\": (" + shape + ",), \"fortran_order\": False, \"descr\": \"<f4\"}", f4),
                                       "x.npy", SeriesFormat::npy);
    std::vector<double> as_float;
    for (double v : kValues) as_float.push_back(static_cast<double>(static_cast<float>(std::abs(v) < 1e38 ? v : 0.5)));
    expect_same(s.values[0], as_float);
}

TEST(BinarySeries, NpyTwoDimensionalColumnsInCAndFortranOrder) {
    // a[i][j] = 10 i + j, 5 rows × 3 columns; a NaN at (3, 1).
    const int rows = 5, cols = 3;
    auto a = [](int i, int j) { return i == 3 && j == 1 ? kNaN : 10.0 * i + j + 0.5; };
    std::string c_order, f_order;
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) put_f64(c_order, a(i, j));
    for (int j = 0; j < cols; ++j)
        for (int i = 0; i < rows; ++i) put_f64(f_order, a(i, j));
    const std::string c = npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (5, 3), }", c_order);
    const std::string f = npy(2, "{'descr': '<f8', 'fortran_order': True, 'shape': (5, 3), }", f_order);
    for (const std::string& file : {c, f}) {
        const auto s = parse_binary_series(file, "x.npy", SeriesFormat::npy, {2, 3, 1});
        ASSERT_EQ(s.rows, rows);
        for (int k = 0; k < 3; ++k) {
            const int j = s.columns[static_cast<std::size_t>(k)] - 1;
            std::vector<double> want;
            for (int i = 0; i < rows; ++i) want.push_back(a(i, j));
            expect_same(s.values[static_cast<std::size_t>(k)], want);
        }
    }
    EXPECT_EQ(error_of(c, SeriesFormat::npy, {4}), "x.npy: column 4 was asked for, but the array of shape (5, 3) holds 3 columns");
}

TEST(BinarySeries, BadSizesAndHeadersAreRefusedWithFileAndByte) {
    EXPECT_EQ(error_of(std::string(12345, '\0'), SeriesFormat::f64).rfind("x.f64: 12345 bytes is not a multiple of 8", 0), 0u);
    EXPECT_EQ(error_of(std::string(6, '\0'), SeriesFormat::f32).rfind("x.f32: 6 bytes is not a multiple of 4", 0), 0u);
    EXPECT_EQ(error_of("", SeriesFormat::f64), "x.f64: no samples");
    EXPECT_EQ(error_of(std::string(16, '\0'), SeriesFormat::f64, {2}), "x.f64: column 2 was asked for, but a raw .f64 file holds 1 column");
    std::string eight;
    put_f64(eight, 1.0);
    const auto header_error = [&](const std::string& dict) { return error_of(npy(1, dict, eight), SeriesFormat::npy); };
    EXPECT_EQ(header_error("{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }"), "x.npy: header: dtype '<i4' is not float32/float64");
    EXPECT_EQ(header_error("{'descr': '>f8', 'fortran_order': False, 'shape': (1,), }").rfind("x.npy: header: dtype '>f8' is big-endian", 0), 0u);
    EXPECT_EQ(header_error("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1, 1), }"),
              "x.npy: header: shape (1, 1, 1) has 3 dimensions: a series file holds a 1-D array or a 2-D one of columns");
    EXPECT_EQ(header_error("{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }"),
              "x.npy: data: 8 bytes from byte 128, but the shape (2,) of float64 needs 16");
    EXPECT_EQ(header_error("{'descr': '<f8', 'shape': (1,), 'fortran_order': Maybe}").rfind("x.npy: header: 'fortran_order' is 'Maybe'", 0), 0u);
    EXPECT_EQ(header_error("{'descr': '<f8', 'fortran_order': False}"), "x.npy: header: no 'shape'");
    EXPECT_EQ(error_of("PK\x03\x04 a zip file", SeriesFormat::npy), "x.npy: header: not a .npy file (it does not start with \\x93NUMPY)");
    std::string v4 = npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", eight);
    v4[6] = 4;
    EXPECT_EQ(error_of(v4, SeriesFormat::npy), "x.npy: header: format version 4.0 is not 1.0, 2.0 or 3.0");
    EXPECT_EQ(error_of(v4.substr(0, 40), SeriesFormat::npy).rfind("x.npy: header:", 0), 0u);
}

TEST(BinarySeries, InfinitiesAndOverflowingValuesAreRefusedAtTheirByte) {
    std::string bytes;
    for (double v : {1.0, kNaN, 2.0, std::numeric_limits<double>::infinity()}) put_f64(bytes, v);
    EXPECT_EQ(error_of(bytes, SeriesFormat::f64), "x.f64: byte 24 (sample 4): infinite value (NaN marks a missing sample)");
    std::string big;
    for (double v : {1.0, -1.35e154}) put_f64(big, v);
    EXPECT_EQ(error_of(big, SeriesFormat::f64).rfind("x.f64: byte 8 (sample 2): value -1.35e+154 is too large", 0), 0u)
        << error_of(big, SeriesFormat::f64);
    // In a C-order array the first bad value in the file is named, with its column.
    std::string c;
    for (double v : {0.0, 1.0, 2.0, -std::numeric_limits<double>::infinity(), 4.0, std::numeric_limits<double>::infinity()}) put_f64(c, v);
    EXPECT_EQ(error_of(npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }", c), SeriesFormat::npy, {2, 1}),
              "x.npy: byte 152 (sample 2, column 2): infinite value (NaN marks a missing sample)");
}

TEST(BinarySeries, ResultsAndErrorsDoNotDependOnTheThreadCount) {
    // Several of the reader's fixed chunks (2^20 rows), with a bad value late in the file.
    const std::int64_t n = 3 * (std::int64_t{1} << 20) + 17;
    std::string bytes;
    bytes.reserve(static_cast<std::size_t>(n) * 8);
    std::vector<double> want;
    for (std::int64_t i = 0; i < n; ++i) {
        want.push_back(i % 1000 == 7 ? kNaN : std::sin(0.001 * static_cast<double>(i)));
        put_f64(bytes, want.back());
    }
    std::string bad = bytes;
    bad.replace(static_cast<std::size_t>(n - 5) * 8, 8, std::string("\0\0\0\0\0\0\xf0\x7f", 8));  // +inf
    for (unsigned threads : {1u, 2u, 3u}) {
        const allan::ScopedThreads scope(threads);
        expect_same(parse_binary_series(bytes, "x.f64", SeriesFormat::f64).values[0], want);
        EXPECT_EQ(error_of(bad, SeriesFormat::f64), "x.f64: byte " + std::to_string((n - 5) * 8) + " (sample " + std::to_string(n - 4) +
                                                        "): infinite value (NaN marks a missing sample)");
    }
}

TEST(BinarySeries, WritersGiveTheBytesOfTheFormat) {
    const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(kValues.data(), static_cast<Eigen::Index>(kValues.size()));
    const std::string path = allan::test::scratch_path("written.npy"), raw = allan::test::scratch_path("written.f32");
    allan::io::write_npy(path, v);
    allan::io::write_binary_series(raw, v, SeriesFormat::f32);
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::string data;
    for (double x : kValues) put_f64(data, x);
    EXPECT_EQ(file, npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (9,), }", data));
    std::ifstream in32(raw, std::ios::binary);
    const std::string file32((std::istreambuf_iterator<char>(in32)), std::istreambuf_iterator<char>());
    std::string data32;
    for (double x : kValues) put_f32(data32, static_cast<float>(x));
    EXPECT_EQ(file32, data32);
    EXPECT_EQ(allan::io::npy_header(7, SeriesFormat::f32, 2).size() % 64, 0u);
}

}  // namespace

namespace {

// Writes `bytes` to a scratch file named `name` and returns its path.
std::string scratch_file(const std::string& name, const std::string& bytes) {
    const std::string path = allan::test::scratch_path(name);
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

TEST(BinarySeries, Float64ColumnsAreReadInPlaceAsTheCopyReadsThem) {
    using allan::io::map_binary_columns;
    std::string f8, f4;
    for (double v : kValues) put_f64(f8, v);
    for (double v : kValues) put_f32(f4, static_cast<float>(std::abs(v) < 1e38 ? v : 0.5));
    const auto in_place = map_binary_columns(scratch_file("place.f64", f8), SeriesFormat::f64);
    ASSERT_TRUE(in_place.has_value());
    expect_same(Eigen::VectorXd((*in_place)[0].values()), kValues);
    // A Fortran-order array: each column lies in one piece; C order does not, float32 needs a conversion.
    const int rows = 4, cols = 2;
    auto a = [](int i, int j) { return j == 1 && i == 2 ? kNaN : 3.25 * i - j; };
    std::string fortran, c_order;
    for (int j = 0; j < cols; ++j)
        for (int i = 0; i < rows; ++i) put_f64(fortran, a(i, j));
    for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) put_f64(c_order, a(i, j));
    const std::string f_path = scratch_file("place_f.npy", npy(1, "{'descr': '<f8', 'fortran_order': True, 'shape': (4, 2), }", fortran));
    const auto columns = map_binary_columns(f_path, SeriesFormat::npy, {2, 1});
    ASSERT_TRUE(columns.has_value());
    const auto copied = read_binary_series(f_path, SeriesFormat::npy, {2, 1});
    for (std::size_t k = 0; k < 2; ++k) {
        std::vector<double> want(copied.values[k].data(), copied.values[k].data() + copied.values[k].size());
        expect_same(Eigen::VectorXd((*columns)[k].values()), want);
    }
    EXPECT_FALSE(map_binary_columns(scratch_file("place_c.npy", npy(1, "{'descr': '<f8', 'fortran_order': False, 'shape': (4, 2), }", c_order)),
                                    SeriesFormat::npy, {1})
                     .has_value());
    EXPECT_FALSE(map_binary_columns(scratch_file("place.f32", f4), SeriesFormat::f32).has_value());
    EXPECT_FALSE(map_binary_columns("-", SeriesFormat::f64).has_value());
}

TEST(BinarySeries, InPlaceReadingRefusesWhatTheCopyRefuses) {
    using allan::io::map_binary_columns;
    std::string bytes;
    for (double v : {1.0, kNaN, 2.0, std::numeric_limits<double>::infinity()}) put_f64(bytes, v);
    const std::string path = scratch_file("place_bad.f64", bytes);
    const auto message = [](auto&& read) {
        try {
            read();
        } catch (const allan::parse_error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string copied = message([&] { read_binary_series(path, SeriesFormat::f64); });
    EXPECT_NE(copied.find("byte 24 (sample 4): infinite value"), std::string::npos) << copied;
    EXPECT_EQ(message([&] { map_binary_columns(path, SeriesFormat::f64); }), copied);
    const std::string odd = scratch_file("place_odd.f64", std::string(12, '\0'));
    EXPECT_NE(message([&] { map_binary_columns(odd, SeriesFormat::f64); }).find("12 bytes is not a multiple of 8"), std::string::npos);
    // An empty file is not mapped: the copy says why ("no samples").
    EXPECT_FALSE(map_binary_columns(scratch_file("place_empty.f64", ""), SeriesFormat::f64).has_value());
}

}  // namespace
