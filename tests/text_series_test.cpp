// The text-series reader: formats it accepts, and a parse_error at file:line:column for everything else.

#include <allan/error.hpp>
#include <allan/io/text_series.hpp>
#include <allan/parallel.hpp>

#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

namespace {

using allan::io::parse_text_series;
using allan::io::read_text_series;

TEST(TextSeries, OneValuePerLineWithComments) {
    const auto t = parse_text_series("# header\n% rtklib style\n1.5\n\n  -2e-3 # trailing\n+4\n", "s");
    ASSERT_EQ(t.rows, 3);
    EXPECT_EQ(t.values[0](0), 1.5);
    EXPECT_EQ(t.values[0](1), -2e-3);
    EXPECT_EQ(t.values[0](2), 4.0);
}

TEST(TextSeries, ColumnsBySpacesTabsAndCommasAndCrlf) {
    // Columns 1 and 2 (a date and a time, a label) are not numbers and are not selected.
    const auto t = parse_text_series("2024/08/22 11:00:00 1, 2 ,3\r\nlabel\t0\t4,5 , 6\r\n", "s", {5, 3});
    ASSERT_EQ(t.rows, 2);
    EXPECT_EQ(t.values[0](0), 3.0);
    EXPECT_EQ(t.values[0](1), 6.0);
    EXPECT_EQ(t.values[1](0), 1.0);
    EXPECT_EQ(t.values[1](1), 4.0);
    EXPECT_EQ(t.columns, (std::vector<int>{5, 3}));
}

TEST(TextSeries, NanMarksAMissingSample) {
    const auto t = parse_text_series("1\nnan\nNaN\n2\n", "s");
    ASSERT_EQ(t.rows, 4);
    EXPECT_TRUE(std::isnan(t.values[0](1)));
    EXPECT_TRUE(std::isnan(t.values[0](2)));
}

TEST(TextSeries, ReadsGzipAndPlainFiles) {
    const std::string text = "# x\n0.25\n-1\n";
    const std::string gz = allan::test::scratch_path("series.txt.gz");
    const std::string plain = allan::test::scratch_path("series.txt");
    gzFile f = gzopen(gz.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    std::ofstream(plain) << text;
    for (const std::string& path : {gz, plain}) {
        const auto t = read_text_series(path);
        ASSERT_EQ(t.rows, 2) << path;
        EXPECT_EQ(t.values[0](0), 0.25);
    }
    // The bundled GPS set: Stable32 reports 241 218 phase points.
    EXPECT_EQ(read_text_series(allan::test::data_path("stable32/gps_1pps_phase_data.txt.gz")).rows, 241218);
}

// Expects a parse_error whose message starts with "source:line:column".
void expect_error_at(const std::string& text, const std::vector<int>& columns, const std::string& where) {
    try {
        parse_text_series(text, "in.txt", columns);
        ADD_FAILURE() << "no error for: " << text;
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(where + ": ", 0), 0u) << e.what();
    }
}

TEST(TextSeries, ErrorsNameLineAndColumn) {
    expect_error_at("1\n2\nabc\n", {1}, "in.txt:3:1");
    expect_error_at("1 2\n3 4x\n", {2}, "in.txt:2:3");
    expect_error_at("1 2 3\n4 5\n", {3}, "in.txt:2:4");
    expect_error_at("1,,3\n", {3}, "in.txt:1:3");
    expect_error_at(",1\n", {1}, "in.txt:1:1");
    expect_error_at("1,\n", {2}, "in.txt:1:3");
    expect_error_at("1\ninf\n", {1}, "in.txt:2:1");
    expect_error_at("1\n1e999\n", {1}, "in.txt:2:1");
    expect_error_at("# only comments\n\n", {1}, "in.txt");
}

TEST(TextSeries, ErrorClassesAndFiles) {
    EXPECT_THROW(read_text_series("/nonexistent/series.txt"), allan::parse_error);
    EXPECT_THROW(parse_text_series("1\n", "s", {0}), allan::invalid_argument);
    EXPECT_THROW(parse_text_series("1\n", "s", {}), allan::invalid_argument);
    try {
        read_text_series("/nonexistent/series.txt");
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(e.file(), "/nonexistent/series.txt");
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
    }
}

// The message of the parse_error (or invalid_argument) the text gives; "" when it parses.
std::string error_of(const std::string& text, const allan::io::TextFormat& format = {}, const std::vector<int>& columns = {1}) {
    try {
        parse_text_series(text, "in.txt", columns, format);
    } catch (const allan::error& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(TextSeries, DecimalCommasAreRefusedWithAHint) {
    // Read as columns, "1,288185" would be the value 1: refused where it first appears.
    const std::string one = error_of("1.5\n1,288185\n");
    EXPECT_EQ(one.rfind("in.txt:2:1: '1,288185': decimal comma? use --decimal-comma", 0), 0u) << one;
    EXPECT_EQ(error_of("1,2;3,4\n").rfind("in.txt:1:1: '1,2': decimal comma?", 0), 0u) << error_of("1,2;3,4\n");
    EXPECT_TRUE(contains(error_of("7 -0,5e-3\n"), "in.txt:1:3: '-0,5e-3': decimal comma?")) << error_of("7 -0,5e-3\n");
    // ';' is no separator without the option: its token says where the comma belongs.
    EXPECT_TRUE(contains(error_of("1.5;2.5\n"), "decimal comma? use --decimal-comma")) << error_of("1.5;2.5\n");
    // Commas that separate columns stay separators: a '.', a blank beside a comma, or several commas in a token.
    EXPECT_EQ(parse_text_series("1.5,2\n", "s", {2}).values[0](0), 2.0);
    EXPECT_EQ(parse_text_series("1, 2\n", "s", {2}).values[0](0), 2.0);
    EXPECT_EQ(parse_text_series("1,2,3\n", "s", {3}).values[0](0), 3.0);
}

TEST(TextSeries, DecimalCommaOptionReadsCommaNumbersInBlankOrSemicolonColumns) {
    const allan::io::TextFormat comma{true};
    const auto t = parse_text_series("1,288185\n-2,5e-3 ; 7\n3;4,25\n", "s", {1}, comma);
    ASSERT_EQ(t.rows, 3);
    EXPECT_EQ(t.values[0](0), 1.288185);
    EXPECT_EQ(t.values[0](1), -2.5e-3);
    EXPECT_EQ(t.values[0](2), 3.0);
    const auto second = parse_text_series("1,5 2,5\n3;4,25\n", "s", {2}, comma);
    EXPECT_EQ(second.values[0](0), 2.5);
    EXPECT_EQ(second.values[0](1), 4.25);
    // A '.' is refused (it may be a thousands separator), and so is an empty field between ';'.
    EXPECT_TRUE(contains(error_of("1.5\n", comma), "in.txt:1:1: not a number: '1.5' (with --decimal-comma")) << error_of("1.5\n", comma);
    EXPECT_TRUE(contains(error_of("1;;3\n", comma, {3}), "in.txt:1:3: empty field before ';'")) << error_of("1;;3\n", comma, {3});
}

TEST(TextSeries, ByteOrderMarkAndEveryLineEnd) {
    for (const std::string text : {"\xEF\xBB\xBF" "1.25\n2\n3\n", "1.25\r2\r3\r", "1.25\r\n2\r\n3", "1.25\n2\r3\r\n"}) {
        const auto t = parse_text_series(text, "s");
        ASSERT_EQ(t.rows, 3) << text;
        EXPECT_EQ(t.values[0](0), 1.25);
        EXPECT_EQ(t.values[0](2), 3.0);
    }
    // CR-only lines are numbered as lines: the error is on the third.
    EXPECT_EQ(error_of("1\r2\rx\r").rfind("in.txt:3:1:", 0), 0u) << error_of("1\r2\rx\r");
    EXPECT_EQ(error_of("\xEF\xBB\xBFx\n").rfind("in.txt:1:1: not a number: 'x'", 0), 0u) << error_of("\xEF\xBB\xBFx\n");
}

TEST(TextSeries, BadTokensAreQuotedShortWithBytesEscaped) {
    const std::string huge(1 << 20, '7');
    const std::string e = error_of("1\n" + huge + "x\n");
    EXPECT_LT(e.size(), 140u) << e.substr(0, 200);
    EXPECT_TRUE(contains(e, "'" + std::string(60, '7') + "'... (1048577 bytes)")) << e;
    // A few stray bytes in text (a long comment keeps them below the binary threshold) are escaped.
    const std::string pad = "# " + std::string(400, '-') + "\n";
    const std::string escaped = error_of(pad + "2\x01\xff\n");
    EXPECT_TRUE(contains(escaped, "in.txt:2:1: not a number: '2\\x01\\xFF'")) << escaped;
    // 15 escaped bytes fill the 60 characters (4 each); the 16th is cut.
    std::string fifteen;
    for (int i = 0; i < 15; ++i) fifteen += "\\x02";
    const std::string controls = error_of(pad + std::string(16, '\x02') + "\n");
    EXPECT_TRUE(contains(controls, "'" + fifteen + "'... (16 bytes)")) << controls;
}

TEST(TextSeries, BinaryInputIsNamedWithoutItsBytes) {
    const std::string nul = error_of(std::string("1.5\n2.5\n3\0\x01\x02\n", 10));
    EXPECT_EQ(nul, "in.txt: binary data at line 3 (a NUL byte): not a text series");
    std::string noise = "1.5\n";
    for (int i = 0; i < 400; ++i) noise += static_cast<char>(0x80 + (i * 37) % 64);  // continuation bytes: no UTF-8
    const std::string e = error_of(noise);
    EXPECT_EQ(e.rfind("in.txt: binary data at line 2 (", 0), 0u) << e;
    EXPECT_TRUE(contains(e, "not a text series")) << e;
    EXPECT_EQ(e.find('\x80'), std::string::npos);
    // UTF-8 in a comment is text.
    EXPECT_EQ(parse_text_series("# µs, σ — ok\n1\n", "s").rows, 1);
}

TEST(TextSeries, ValuesWhoseSquaresOverflowAreRefusedWithTheirLine) {
    // √DBL_MAX = 1.3407807929942596e154: its square is finite, 1.35e154's is not.
    EXPECT_NEAR(allan::io::largest_series_value() * allan::io::largest_series_value() / 1.7976931348623157e308, 1.0, 1e-15);
    EXPECT_EQ(parse_text_series("1.34e154\n-1.34e154\n", "s").rows, 2);
    EXPECT_TRUE(contains(error_of("1\n1e308\n"), "in.txt:2:1: value '1e308' is too large")) << error_of("1\n1e308\n");
    EXPECT_TRUE(contains(error_of("1\n-1.35e154\n"), "in.txt:2:1: value '-1.35e154' is too large"));
}

TEST(TextSeries, DashIsStandardInputInMessages) {
    EXPECT_EQ(error_of("x\n").rfind("in.txt:1:1", 0), 0u);
    try {
        parse_text_series("x\n", "-");
        ADD_FAILURE();
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("standard input:1:1: not a number", 0), 0u) << e.what();
    }
}

// --- large inputs: the reader's 1 MiB blocks and 16 MiB reads -------------------------------------------

// Line k of a long file: a value with 17 significant digits, padded by `width` (0: none) to a fixed length.
std::string long_line(std::int64_t k, std::size_t width, const char* end) {
    char number[40];
    std::snprintf(number, sizeof number, "%.17g", std::sin(0.37 * static_cast<double>(k)) * std::pow(10.0, static_cast<double>(k % 13) - 6));
    std::string line = number;
    if (width > 0) line = std::string(width - line.size() - std::strlen(end), ' ') + line;
    return line + end;
}

double long_value(std::int64_t k) { return std::sin(0.37 * static_cast<double>(k)) * std::pow(10.0, static_cast<double>(k % 13) - 6); }

// A file of `lines` lines, read by read_text_series on 1 and 3 threads, each value equal to the one written.
void expect_long_file_reads_back(std::int64_t lines, std::size_t width, const char* end) {
    std::string text;
    for (std::int64_t k = 0; k < lines; ++k) text += long_line(k, width, end);
    const std::string path = allan::test::scratch_path("long.txt");
    std::ofstream(path, std::ios::binary) << text;
    for (unsigned threads : {1u, 3u}) {
        const allan::ScopedThreads scope(threads);
        const auto t = read_text_series(path);
        ASSERT_EQ(t.rows, lines) << end;
        for (std::int64_t k = 0; k < lines; ++k)
            if (t.values[0](k) != long_value(k)) {
                ADD_FAILURE() << "line " << k + 1 << ": " << t.values[0](k) << " != " << long_value(k);
                break;
            }
        EXPECT_FALSE(t.maybe_solution);
    }
    std::remove(path.c_str());
}

TEST(TextSeries, LongFilesAcrossBlockAndReadBoundaries) {
    // 17 MiB and more: lines split by the 16 MiB read and by 1 MiB blocks; lines of varying length (LF).
    expect_long_file_reads_back(800000, 0, "\n");
    // Lines of 97 bytes ending in CRLF: 16 MiB + 1 = 97 · 172961, so the first read ends between a CR and its LF.
    expect_long_file_reads_back(180000, 97, "\r\n");
    // Lines of 64 bytes ending in a CR alone: the first read ends on a CR, which ends a line.
    expect_long_file_reads_back(280000, 64, "\r");
}

TEST(TextSeries, ErrorsPastTheFirstBlockNameTheirLineOnEveryThreadCount) {
    std::string text;
    for (std::int64_t k = 0; k < 900000; ++k) text += k == 812345 ? "abc\n" : long_line(k, 0, "\n");
    const std::string path = allan::test::scratch_path("bad_long.txt");
    std::ofstream(path, std::ios::binary) << text;
    for (unsigned threads : {1u, 2u, 4u}) {
        const allan::ScopedThreads scope(threads);
        try {
            read_text_series(path, {1});
            ADD_FAILURE() << "no error";
        } catch (const allan::parse_error& e) {
            EXPECT_EQ(std::string(e.what()), path + ":812346:1: not a number: 'abc'") << e.what();
        }
        EXPECT_EQ(error_of(text, {}, {2}).rfind("in.txt:1:", 0), 0u);  // the first row lacks column 2
        // A NUL byte anywhere is named first, even after a bad row.
        std::string nul = text;
        nul[nul.size() - 3] = '\0';
        EXPECT_EQ(error_of(nul), "in.txt: binary data at line 900000 (a NUL byte): not a text series");
    }
    std::remove(path.c_str());
}

TEST(TextSeries, SolutionLikeTextIsFlaggedForTheCallerThatTellsThemApart) {
    EXPECT_FALSE(parse_text_series("1\n# plain comment 2.5\n2\n", "s").maybe_solution);
    EXPECT_TRUE(parse_text_series("% GPST x-ecef(m)\n1\n", "s").maybe_solution);
    EXPECT_TRUE(parse_text_series("$GPGGA,1,2\n", "s", {2}).maybe_solution);
}

}  // namespace
