// The GSI F3/F5 coordinate reader: the GEONET 960627 (TSUKUBA3) files of 2019 and 2025
// (tests/data/gnss/SOURCE-nmea-gsi.md) against the values those files give, quoted here, and a parse_error at
// file:line:column for bad input.

#include <allan/error.hpp>
#include <allan/io/gsi_coordinates.hpp>
#include <allan/io/solution.hpp>

#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using allan::parse_error;
using allan::io::gsi_coordinates_at;
using allan::io::parse_gsi_coordinates;
using allan::io::read_gsi_coordinates;
using allan::io::seconds_since_gps_epoch;
using allan::io::StationCoordinates;

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void expect_error(const std::string& text, std::int64_t line, std::int64_t column, const std::string& what) {
    try {
        parse_gsi_coordinates(text, "t.pos");
        ADD_FAILURE() << "no parse_error; expected " << what;
    } catch (const parse_error& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.column(), column) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
}

const std::string kSite = "+SITE/INF\n ID           960627\n E_NAME       TSUKUBA3\n-SITE/INF\n\n";
const std::string kRow =
    " 2025 06 06 12:00:00 -3.9572354717E+06  3.3103681924E+06  3.7375297072E+06  3.6103633288E+01  "
    "1.4008631950E+02  6.9826230991E+01 \n";

TEST(GsiCoordinates, F3File2019WithEucJpName) {
    const std::string path = allan::test::data_path("gnss/960627.19.pos");
    const std::string bytes = file_bytes(path);
    // J_NAME is EUC-JP: bytes 0xA4.. that are not valid UTF-8 (0xA4 is a continuation byte with no lead).
    ASSERT_NE(bytes.find("\xA4\xC4"), std::string::npos);

    const std::vector<StationCoordinates> rows = read_gsi_coordinates(path);
    ASSERT_EQ(rows.size(), 365u);
    EXPECT_EQ(rows.front().name, "TSUKUBA3");
    EXPECT_EQ(rows.front().line, 21);
    EXPECT_EQ(rows.front().time, seconds_since_gps_epoch(2019, 1, 1, 12, 0, 0));
    EXPECT_EQ(rows.back().time, seconds_since_gps_epoch(2019, 12, 31, 12, 0, 0));

    const StationCoordinates r = gsi_coordinates_at(rows, 2019, 8, 27);
    EXPECT_EQ(r.x, -3957235.3596);
    EXPECT_EQ(r.y, 3310368.1892);
    EXPECT_EQ(r.z, 3737529.6986);
    EXPECT_EQ(r.lat, 36.103633693);
    EXPECT_EQ(r.lon, 140.08631873);
    EXPECT_NEAR(r.h, 69.750035, 5e-7);
    EXPECT_EQ(r.time, seconds_since_gps_epoch(2019, 8, 27, 12, 0, 0));
    EXPECT_EQ(r.line, 20 + 31 + 28 + 31 + 30 + 31 + 30 + 31 + 27);  // day-of-year 239
}

TEST(GsiCoordinates, F5File2025) {
    const std::vector<StationCoordinates> rows = read_gsi_coordinates(allan::test::data_path("gnss/960627.25.pos"));
    ASSERT_EQ(rows.size(), 365u);
    EXPECT_EQ(rows.front().name, "TSUKUBA3");
    const StationCoordinates r = gsi_coordinates_at(rows, 2025, 6, 6);
    EXPECT_EQ(r.x, -3957235.4717);
    EXPECT_EQ(r.y, 3310368.1924);
    EXPECT_EQ(r.z, 3737529.7072);
    EXPECT_EQ(r.lat, 36.103633288);
    EXPECT_EQ(r.lon, 140.0863195);
    EXPECT_NEAR(r.h, 69.826231, 5e-7);

    EXPECT_THROW(gsi_coordinates_at(rows, 2019, 8, 27), allan::invalid_argument);
    EXPECT_THROW(gsi_coordinates_at(rows, 2026, 1, 1), allan::invalid_argument);
    EXPECT_THROW(gsi_coordinates_at({}, 2025, 6, 6), allan::invalid_argument);
    try {
        gsi_coordinates_at(rows, 2024, 12, 31);
    } catch (const allan::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("2024-12-31"), std::string::npos) << e.what();
    }
}

TEST(GsiCoordinates, GzipCrlfAndIdFallback) {
    const std::string text = file_bytes(allan::test::data_path("gnss/960627.25.pos"));
    const std::string path = allan::test::scratch_path("gsi.pos.gz");
    gzFile gz = gzopen(path.c_str(), "wb");
    ASSERT_NE(gz, nullptr);
    gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
    gzclose(gz);
    EXPECT_EQ(read_gsi_coordinates(path).size(), 365u);
    std::remove(path.c_str());

    std::string crlf;
    for (char c : kSite + "+DATA\n*comment\n" + kRow + "-DATA\n") crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const auto rows = parse_gsi_coordinates(crlf, "s");
    ASSERT_EQ(rows.size(), 1u);
    EXPECT_EQ(rows[0].line, 8);
    EXPECT_EQ(rows[0].x, -3957235.4717);

    const auto no_e_name = parse_gsi_coordinates("+SITE/INF\n ID           960627\n-SITE/INF\n+DATA\n" + kRow + "-DATA\n", "s");
    EXPECT_EQ(no_e_name.at(0).name, "960627");
}

TEST(GsiCoordinates, ErrorsNameLineAndColumn) {
    const std::string d = kSite + "+DATA\n";  // rows start on line 7
    expect_error(d + kRow, 6, 1, "+DATA is not closed by -DATA");
    expect_error(d + kRow + "-SITE/INF\n", 8, 1, "'-SITE/INF' closes +DATA");
    expect_error(kSite + "-DATA\n", 6, 1, "closes no open block");
    expect_error(kSite + "+DATA\n+SOLVER/INF\n", 7, 1, "opened inside +DATA (line 6)");
    expect_error(kSite + "stray text\n+DATA\n" + kRow + "-DATA\n", 6, 1, "text outside");
    std::string row = kRow;
    row.replace(row.find("3.3103681924E+06"), 16, "3.31036B1924E+06");
    expect_error(d + row + "-DATA\n", 7, 41, "bad Y: '3.31036B1924E+06'");
    expect_error(d + " 2025 02 29 12:00:00" + kRow.substr(20) + "-DATA\n", 7, 2, "date out of range");
    expect_error(d + " 2025 06 06 12:00-00" + kRow.substr(20) + "-DATA\n", 7, 13, "bad time (HH:MM:SS)");
    expect_error(d + " 2025 06 06 24:00:00" + kRow.substr(20) + "-DATA\n", 7, 13, "time out of range");
    expect_error(d + " 25 06 06 12:00:00" + kRow.substr(20) + "-DATA\n", 7, 2, "bad year");
    const std::string cut = kRow.substr(0, kRow.rfind("6.98")) ;
    std::string trimmed = cut;
    while (trimmed.back() == ' ') trimmed.pop_back();
    expect_error(d + cut + "\n-DATA\n", 7, static_cast<std::int64_t>(trimmed.size() + 1), "row has 9 fields, 10 expected");
    expect_error(d + kRow.substr(0, kRow.size() - 1) + " 1.0\n-DATA\n", 7, static_cast<std::int64_t>(kRow.size() + 1),
                 "row has 11 fields");
    expect_error(kSite, 0, 0, "no +DATA block");
    expect_error(d + "*only a comment\n-DATA\n", 0, 0, "no coordinate rows");
    expect_error(d + kRow + std::string("\0-DATA\n", 7), 8, 0, "binary");
}

}  // namespace
