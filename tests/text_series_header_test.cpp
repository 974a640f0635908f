// The text-series reader's header lines, named columns and skipped rows (text_series.hpp): each value read
// back equals the one written, the same by name as by number, and every refusal names its file and line.

#include <allan/error.hpp>
#include <allan/io/text_series.hpp>
#include <allan/parallel.hpp>

#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using allan::io::parse_text_series;
using allan::io::read_text_series;
using allan::io::TextFormat;
using Names = std::vector<std::string>;

// The value written in row r, column c of every generated table (17 significant digits: read back exactly).
double cell(std::int64_t r, int c) { return std::sin(0.37 * static_cast<double>(r) + c) * std::pow(10.0, c - 2); }

// `rows` rows of `columns` values after `head`, separated by `sep`, each line ended by `end`.
std::string table(const std::string& head, std::int64_t rows, int columns, const std::string& sep = ",", const std::string& end = "\n") {
    std::string text = head;
    char number[40];
    for (std::int64_t r = 0; r < rows; ++r) {
        for (int c = 0; c < columns; ++c) {
            std::snprintf(number, sizeof number, "%.17g", cell(r, c));
            text += (c > 0 ? sep : "") + std::string(number);
        }
        text += end;
    }
    return text;
}

std::string write_file(const std::string& name, const std::string& text) {
    const std::string path = allan::test::scratch_path(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// Column `c` (0-based in the table) of `rows` rows, as written.
void expect_column(const Eigen::VectorXd& v, std::int64_t rows, int c) {
    ASSERT_EQ(v.size(), rows);
    for (std::int64_t r = 0; r < rows; ++r)
        if (v(r) != cell(r, c)) {
            ADD_FAILURE() << "row " << r << " column " << c << ": " << v(r) << " != " << cell(r, c);
            return;
        }
}

// The message of the allan::error the text gives with `names`; "" when it parses.
std::string error_of(const std::string& text, const Names& names, const TextFormat& format = {}) {
    try {
        parse_text_series(text, "in.txt", names, format);
    } catch (const allan::error& e) {
        return e.what();
    }
    return "";
}

std::string error_of(const std::string& text, const std::vector<int>& columns, const TextFormat& format = {}) {
    try {
        parse_text_series(text, "in.txt", columns, format);
    } catch (const allan::error& e) {
        return e.what();
    }
    return "";
}

bool starts_with(const std::string& s, const std::string& head) { return s.rfind(head, 0) == 0; }
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(TextSeriesHeader, AHeaderLineIsNotDataAndNamesSelectItsColumns) {
    const std::string text = table("time,gx,gy,gz\n", 50, 4);
    const auto by_name = parse_text_series(text, "s", Names{"gz", "gx"});
    ASSERT_EQ(by_name.rows, 50);
    expect_column(by_name.values[0], 50, 3);
    expect_column(by_name.values[1], 50, 1);
    EXPECT_EQ(by_name.columns, (std::vector<int>{4, 2}));
    EXPECT_EQ(by_name.names, (Names{"gz", "gx"}));
    // By number: the same values; the header's names come along.
    const auto by_number = parse_text_series(text, "s", {4, 2});
    EXPECT_EQ(by_number.values[0], by_name.values[0]);
    EXPECT_EQ(by_number.values[1], by_name.values[1]);
    EXPECT_EQ(by_number.names, (Names{"gz", "gx"}));
    // Without a header, no names.
    EXPECT_TRUE(parse_text_series(table("", 5, 2), "s", {2}).names.empty());
}

// Integer columns separated by commas alone (`0,12`) look like decimal commas; a header with commas says
// they separate columns. Without the header such a row is still refused, with the hint.
TEST(TextSeriesHeader, ACommaSeparatedHeaderMakesIntegerCommaRowsColumns) {
    const std::string rows = "0,12\n1,-7\n2,30\n";
    const auto t = parse_text_series("t,counts\n" + rows, "s", Names{"counts"});
    ASSERT_EQ(t.rows, 3);
    EXPECT_EQ(t.values[0], (Eigen::VectorXd(3) << 12, -7, 30).finished());
    const auto commented = parse_text_series("# t,counts\n" + rows, "s", Names{"t"});
    EXPECT_EQ(commented.values[0], (Eigen::VectorXd(3) << 0, 1, 2).finished());
    EXPECT_TRUE(contains(error_of(rows, std::vector<int>{2}), "decimal comma?"));
    // A blank-separated header says nothing about commas: the hint stays.
    EXPECT_TRUE(contains(error_of("t counts\n" + rows, std::vector<int>{2}), "decimal comma?"));
}

TEST(TextSeriesHeader, BlankSeparatedHeadersCommentsAndATrailingComment) {
    // Blank-separated names, comments and blank lines before the header, a comment after it.
    const auto t = parse_text_series("# logged 2024-08-22\n\n  t  ax\tay # [m/s^2]\n" + table("", 20, 3, " \t"), "s", Names{"ay"});
    expect_column(t.values[0], 20, 2);
    // A '.' or 'e' starting a name does not make it a number; nan and inf do (they are data rows).
    expect_column(parse_text_series(table(".x,e1,nanoseconds\n", 5, 3), "s", Names{"nanoseconds"}).values[0], 5, 2);
    EXPECT_TRUE(starts_with(error_of("nan,x\n1,2\n", Names{"x"}), "in.txt:1: column 'x' asked for by name, but no header line")) << error_of("nan,x\n1,2\n", Names{"x"});
    // With a decimal comma, ';' separates the header's fields as the data's.
    TextFormat comma;
    comma.decimal_comma = true;
    const auto dc = parse_text_series("zeit;gier rate [°/s]\n0;1,5\n1;-2,25\n", "s", Names{"gier rate"}, comma);
    ASSERT_EQ(dc.rows, 2);
    EXPECT_EQ(dc.values[0](0), 1.5);
    EXPECT_EQ(dc.values[0](1), -2.25);
}

TEST(TextSeriesHeader, EurocCommentHeaderAndItsUnitsInBrackets) {
    // EuRoC MAV's imu0/data.csv: the header is a '#' comment whose names carry units in brackets.
    const std::string head =
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],"
        "a_RS_S_z [m s^-2]\n";
    const std::string path = write_file("euroc.csv", table(head, 300, 7));
    const auto t = read_text_series(path, Names{"w_RS_S_y", "a_RS_S_z [m s^-2]"});
    expect_column(t.values[0], 300, 2);
    expect_column(t.values[1], 300, 6);
    EXPECT_EQ(t.columns, (std::vector<int>{3, 7}));
    EXPECT_EQ(t.names, (Names{"w_RS_S_y [rad s^-1]", "a_RS_S_z [m s^-2]"}));
    // By number the comment is only a comment.
    const auto numbered = read_text_series(path, {3});
    EXPECT_EQ(numbered.values[0], t.values[0]);
    EXPECT_TRUE(numbered.names.empty());
}

TEST(TextSeriesHeader, TheCommentCharacterIsNoPartOfAName) {
    const std::string head = "%time,field.header.seq\n";
    EXPECT_TRUE(starts_with(error_of(table(head, 4, 2), Names{"%time"}), "in.txt:1: no column '%time' in the header; its fields: 'time', "))
        << error_of(table(head, 4, 2), Names{"%time"});
}

TEST(TextSeriesHeader, RostopicCommentHeader) {
    const std::string head =
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.angular_velocity.x,field.angular_velocity.y\n";
    const auto t = parse_text_series(table(head, 40, 6), "s", Names{"field.angular_velocity.y", "time"});
    expect_column(t.values[0], 40, 5);
    expect_column(t.values[1], 40, 0);
    // Only the last comment line before the data counts, and only with as many fields as the data row.
    EXPECT_TRUE(starts_with(error_of("# a,b,c\n1,2\n", Names{"a"}), "in.txt:2: column 'a' asked for by name, but no header line"))
        << error_of("# a,b,c\n1,2\n", Names{"a"});
    expect_column(parse_text_series("# old a,b\n# a,b\n\n" + table("", 3, 2), "s", Names{"b"}).values[0], 3, 1);
}

TEST(TextSeriesHeader, MissingAmbiguousAndRepeatedNamesAreRefusedWithTheHeaderLine) {
    const std::string text = "# preamble\ntime,gx,gy\n" + table("", 3, 3);
    const std::string missing = error_of(text, Names{"gx", "gz"});
    EXPECT_EQ(missing, "in.txt:2: no column 'gz' in the header; its fields: 'time', 'gx', 'gy'");
    // A long header is listed up to its tenth field.
    std::string wide;
    for (int k = 1; k <= 12; ++k) wide += (k > 1 ? "," : "") + std::string("f") + std::to_string(k);
    const std::string many = error_of(wide + "\n" + table("", 2, 12), Names{"g"});
    EXPECT_TRUE(contains(many, "in.txt:1: no column 'g' in the header; its fields: 'f1', 'f2',")) << many;
    EXPECT_TRUE(contains(many, "'f10', … (12 fields)")) << many;
    EXPECT_FALSE(contains(many, "'f11'")) << many;
    // A name two fields match, a header field written twice, two names of one field.
    const std::string ambiguous = error_of("x,x [m],y\n" + table("", 2, 3), Names{"x"});
    EXPECT_EQ(ambiguous, "in.txt:1: column name 'x' is ambiguous: fields 1 ('x') and 2 ('x [m]') both match");
    EXPECT_TRUE(starts_with(error_of("gx,gx\n1,2\n", Names{"gx"}), "in.txt:1: column name 'gx' is ambiguous")) << error_of("gx,gx\n1,2\n", Names{"gx"});
    EXPECT_EQ(error_of("gx [rad/s],gy\n1,2\n", Names{"gx", "gx [rad/s]"}),
              "in.txt:1: column names 'gx' and 'gx [rad/s]' both select field 1 ('gx [rad/s]')");
    EXPECT_THROW(parse_text_series("gx\n1\n", "s", Names{"gx", "gx"}), allan::invalid_argument);
    EXPECT_THROW(parse_text_series("gx\n1\n", "s", Names{" "}), allan::invalid_argument);
    EXPECT_THROW(parse_text_series("gx\n1\n", "s", Names{}), allan::invalid_argument);
    // No header at all: the first data row is named.
    EXPECT_TRUE(starts_with(error_of("# c\n\n1,2\n", Names{"gx"}), "in.txt:3: column 'gx' asked for by name")) << error_of("# c\n\n1,2\n", Names{"gx"});
}

TEST(TextSeriesHeader, AHeaderWithoutDataAndTextAfterTheFirstDataRow) {
    EXPECT_EQ(error_of("x\n", std::vector<int>{1}), "in.txt:1:1: not a number: 'x' (read as a header line: no data rows follow)");
    EXPECT_EQ(error_of("  time,gx\n# nothing\n", Names{"gx"}), "in.txt:1:3: a header line, and no data rows follow");
    EXPECT_EQ(error_of("  time,gx\n", Names{"gz"}), "in.txt:1: no column 'gz' in the header; its fields: 'time', 'gx'");
    // One header only, before the data: a second text line, or text after data, is a bad row as before.
    EXPECT_EQ(error_of("time,gx\nunit,deg\n1,2\n", Names{"gx"}), "in.txt:2:6: not a number: 'deg'");
    EXPECT_EQ(error_of("time,gx\n1.5,2\n3.5,4\ntime,gx\n", Names{"gx"}), "in.txt:4:6: not a number: 'gx'");
    EXPECT_EQ(error_of("1.5,2\ntime,gx\n", std::vector<int>{1}), "in.txt:2:1: not a number: 'time'");
}

TEST(TextSeriesHeader, SkipRowsIgnoresAPreambleAndKeepsTheFilesLineNumbers) {
    // The MPU-6050 logger's preamble (shared/data/imu): four lines of settings, then the header.
    const std::string preamble = "Fs,100\nLogging Type,1\nInitialization time,-1\nWaiting time,-1\n";
    TextFormat skip4;
    skip4.skip_rows = 4;
    const std::string text = table(preamble + "ax,ay,az,gx,gy,gz\n", 100, 6);
    const auto t = parse_text_series(text, "s", Names{"gx", "gz"}, skip4);
    expect_column(t.values[0], 100, 3);
    expect_column(t.values[1], 100, 5);
    EXPECT_EQ(parse_text_series(text, "s", {4}, skip4).values[0], t.values[0]);
    // Without it, "Fs,100" is the first data row: no header precedes it.
    EXPECT_TRUE(starts_with(error_of(text, Names{"gx"}), "in.txt:1: column 'gx' asked for by name")) << error_of(text, Names{"gx"});
    // Skipped rows may hold anything, even text that is no comment; numbers after them count from line 1.
    TextFormat skip2;
    skip2.skip_rows = 2;
    EXPECT_EQ(error_of("a,b\n%%%\n1.5,2\n3,x\n", std::vector<int>{2}, skip2), "in.txt:4:3: not a number: 'x'");
    // Skipping every line leaves no data; a negative count is refused.
    EXPECT_EQ(error_of("1\n2\n", std::vector<int>{1}, TextFormat{false, 5}), "in.txt: no data rows");
    EXPECT_THROW(parse_text_series("1\n", "s", {1}, TextFormat{false, -1}), allan::invalid_argument);
}

TEST(TextSeriesHeader, GzipCrlfCrAndByteOrderMark) {
    const std::string text = table("\xEF\xBB\xBFtime,gx,gy\r\n", 200, 3, ",", "\r\n");
    const std::string gz = allan::test::scratch_path("header.csv.gz");
    gzFile f = gzopen(gz.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    for (const std::string& path : {gz, write_file("header_crlf.csv", text)}) {
        const auto t = read_text_series(path, Names{"gy", "time"});
        expect_column(t.values[0], 200, 2);
        expect_column(t.values[1], 200, 0);
        EXPECT_EQ(t.names, (Names{"gy", "time"})) << path;
    }
    // CR alone (old Mac files): the header and the line numbers as with LF.
    const std::string cr = table("time gx\r", 5, 2, " ", "\r") + "1 y\r";
    EXPECT_EQ(error_of(cr, Names{"gx"}), "in.txt:7:3: not a number: 'y'");
}

TEST(TextSeriesHeader, LongFilesWithAHeaderOnEveryThreadCount) {
    // 700 000 rows (about 30 MiB): many 1 MiB blocks and two 16 MiB reads after a header and a skipped preamble.
    const std::int64_t rows = 700000;
    const std::string path = write_file("header_long.csv", table("Fs,100\ntime,gx\n", rows, 2));
    TextFormat skip1;
    skip1.skip_rows = 1;
    for (unsigned threads : {1u, 3u}) {
        const allan::ScopedThreads scope(threads);
        const auto t = read_text_series(path, Names{"gx"}, skip1);
        expect_column(t.values[0], rows, 1);
        EXPECT_FALSE(t.maybe_solution);
    }
    std::remove(path.c_str());
}

TEST(TextSeriesHeader, SkippedRowsBeyondTheFirstRead) {
    // 900 000 skipped lines of 20 bytes: the preamble outlasts the reader's first 16 MiB read.
    std::string text;
    for (int k = 0; k < 900000; ++k) text += "preamble line #....\n";
    text = table(text + "time,gx\n", 10, 2) + "9,z\n";
    const std::string path = write_file("skip_long.csv", text);
    TextFormat skip;
    skip.skip_rows = 900000;
    try {
        read_text_series(path, Names{"gx"}, skip);
        ADD_FAILURE() << "no error";
    } catch (const allan::parse_error& e) {
        EXPECT_EQ(std::string(e.what()), path + ":900012:3: not a number: 'z'");
    }
    std::remove(path.c_str());
}

TEST(TextSeriesHeader, BinaryDataAndSolutionTextInTheHeaderAreStillFound) {
    EXPECT_EQ(error_of(std::string("time,gx\n1,2\n3\0,4\n", 17), Names{"gx"}), "in.txt: binary data at line 3 (a NUL byte): not a text series");
    // A NUL byte is named before a bad name.
    EXPECT_EQ(error_of(std::string("time,gx\n1,2\n3\0,4\n", 17), Names{"gz"}), "in.txt: binary data at line 3 (a NUL byte): not a text series");
    EXPECT_TRUE(parse_text_series("time,latitude(deg)\n1.5,2\n", "s", {2}).maybe_solution);
    EXPECT_TRUE(parse_text_series("$GPGGA\n1.5,2\n", "s", {2}, TextFormat{false, 1}).maybe_solution);
}

}  // namespace
