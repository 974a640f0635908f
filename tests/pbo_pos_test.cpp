// The PBO .pos reader on a small synthetic file with the layout of a PBO/UNAVCO v1.1.0 file (the header
// lines and columns of the format; made-up station and values: the real P156 file is licensed for
// non-commercial use only and is not bundled), and a parse_error at file:line:column for bad input.

#include <allan/error.hpp>
#include <allan/io/pbo_pos.hpp>

#include "support/pbo_sample.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

using allan::parse_error;
using allan::io::parse_pbo_pos;
using allan::io::read_pbo_pos;
using allan::io::seconds_since_gps_epoch;
using allan::io::SolutionFile;
using namespace allan::test::pbo_sample;

void expect_error(const std::string& text, std::int64_t line, std::int64_t column, const std::string& what) {
    try {
        parse_pbo_pos(text, "t.pos");
        ADD_FAILURE() << "no parse_error; expected " << what;
    } catch (const parse_error& e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.column(), column) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
}

// `row` with its whitespace-separated field `index` (0-based) replaced by `value`.
std::string with_field(const std::string& row, std::size_t index, const std::string& value) {
    std::size_t i = 0;
    for (std::size_t k = 0;; ++k) {
        i = row.find_first_not_of(' ', i);
        const std::size_t end = row.find_first_of(" \n", i);
        if (k == index) return row.substr(0, i) + value + row.substr(end);
        i = end;
    }
}

TEST(PboPos, HeaderHasThirtySevenLines) {
    EXPECT_EQ(std::count(kHeader.begin(), kHeader.end(), '\n'), 37);
}

TEST(PboPos, SyntheticFile) {
    const SolutionFile f = parse_pbo_pos(kHeader + kRow1 + kRow2 + kRow3, "s.pos");
    EXPECT_EQ(f.path, "s.pos");
    EXPECT_EQ(f.format, "pbo");
    EXPECT_EQ(f.source_format, allan::io::SolutionFormat::pbo);
    EXPECT_EQ(f.kind, allan::io::PositionKind::enu);
    EXPECT_EQ(f.time_system, allan::io::TimeSystem::gpst);
    EXPECT_EQ(f.skipped, 0);
    ASSERT_TRUE(f.reference_geodetic.has_value());
    EXPECT_EQ((*f.reference_geodetic)[0], 40.5);
    EXPECT_NEAR((*f.reference_geodetic)[1], -123.91, 1e-12);  // 236.09° E
    EXPECT_EQ((*f.reference_geodetic)[2], 100.0);

    ASSERT_EQ(f.epochs.size(), 3u);
    const auto& e = f.epochs[0];
    EXPECT_EQ(e.line, 38);
    EXPECT_EQ(e.time, seconds_since_gps_epoch(2010, 1, 1, 12, 0, 0));
    EXPECT_EQ(e.time, (55197.5 - 44244.0) * 86400.0);  // the MJD column, independently
    EXPECT_EQ(e.a, 0.022);   // dE
    EXPECT_EQ(e.b, -0.111);  // dN
    EXPECT_EQ(e.c, 0.010);   // dU
    EXPECT_EQ(e.sd[0], 0.003);  // Se
    EXPECT_EQ(e.sd[1], 0.002);  // Sn
    EXPECT_EQ(e.sd[2], 0.010);  // Su
    EXPECT_DOUBLE_EQ(e.sd[3], -std::sqrt(0.1 * 0.003 * 0.002));  // Rne
    EXPECT_DOUBLE_EQ(e.sd[4], -std::sqrt(0.2 * 0.002 * 0.010));  // Rnu
    EXPECT_DOUBLE_EQ(e.sd[5], std::sqrt(0.3 * 0.010 * 0.003));   // Reu
    EXPECT_EQ(e.quality, 0);
    EXPECT_EQ(e.satellites, 0);
    EXPECT_EQ(f.epochs[1].time - e.time, 86400.0);
    EXPECT_EQ(f.epochs[1].c, -0.005);
    EXPECT_EQ(f.epochs[2].time - e.time, 3 * 86400.0);  // the gap stays a gap
    EXPECT_EQ(f.epochs[2].sd[3], 0.0);
    EXPECT_EQ(f.epochs[2].line, 40);
}

TEST(PboPos, CrlfGzipAndReferenceLongitudes) {
    std::string crlf;
    for (char c : kHeader + kRow1 + "\n" + kRow2)
        crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const SolutionFile f = parse_pbo_pos(crlf, "s");
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[1].line, 40);

    // A longitude already in (−180, 180], and exactly 180° and 360°.
    auto with_lon = [](const std::string& lon) {
        std::string h = kHeader;
        const std::string from = "236.0900000000";
        h.replace(h.find(from), from.size(), lon);
        return parse_pbo_pos(h + kRow1, "s").reference_geodetic.value()[1];
    };
    EXPECT_EQ(with_lon("-75.5"), -75.5);
    EXPECT_EQ(with_lon("180.0"), 180.0);
    EXPECT_EQ(with_lon("360.0"), 0.0);
    EXPECT_EQ(with_lon("180.5"), -179.5);

    const std::string path = allan::test::scratch_path("pbo.pos");
    std::ofstream(path, std::ios::binary) << kHeader << kRow1;
    EXPECT_EQ(read_pbo_pos(path).epochs.size(), 1u);
    std::remove(path.c_str());
    EXPECT_THROW(read_pbo_pos(path), parse_error);
}

TEST(PboPos, ErrorsNameLineAndColumn) {
    const std::string h = kHeader;
    // Row 38: field columns 2 (date), 11 (time), 18 (MJD), 29 (X).
    expect_error(h + with_field(kRow1, 3, "-27x0000.01000"), 38, 29, "bad X: '-27x0000.01000'");
    expect_error(h + with_field(kRow1, 0, "2010011"), 38, 2, "bad date (YYYYMMDD)");
    expect_error(h + with_field(kRow1, 0, "20100230"), 38, 2, "date out of range");
    expect_error(h + with_field(kRow1, 1, "126000"), 38, 11, "time out of range");
    expect_error(h + with_field(kRow1, 2, "55198.5000"), 38, 18, "MJD 55198.5000 disagrees");
    // Too few fields (the solution type cut off) and too many.
    const std::string cut = kRow1.substr(0, kRow1.size() - 7) + "\n";
    expect_error(h + kRow1 + cut, 39, static_cast<std::int64_t>(cut.size()), "row has 24 fields, 25 expected");
    expect_error(h + kRow1.substr(0, kRow1.size() - 1) + " extra\n", 38, static_cast<std::int64_t>(kRow1.size() + 1),
                 "row has 26 fields");
    // Header problems.
    std::string no_neu = kHeader;
    no_neu.erase(no_neu.find("NEU Reference"), no_neu.find('\n', no_neu.find("NEU Reference")) + 1 - no_neu.find("NEU Reference"));
    expect_error(no_neu + kRow1, 36, 1, "title line before any 'NEU Reference position' line");
    std::string bad_neu = kHeader;
    bad_neu.replace(bad_neu.find("236.0900000000"), 14, "236.09OOOOOOOO");
    expect_error(bad_neu + kRow1, 9, 44, "bad reference longitude");
    expect_error(kHeader.substr(0, kHeader.rfind("*YYYY")) + kRow1, 0, 0, "no '*YYYYMMDD HHMMSS ...' title line");
    expect_error(kHeader + "\n", 0, 0, "no data rows");
    expect_error(kHeader + kRow1 + std::string("\0", 1), 39, 0, "binary");
}

TEST(PboPos, BadSigmaAndCorrelationColumns) {
    try {
        parse_pbo_pos(kHeader + with_field(kRow1, 19, "-0.00300"), "t.pos");
        ADD_FAILURE();
    } catch (const parse_error& e) {
        EXPECT_EQ(e.line(), 38);
        EXPECT_EQ(e.column(), static_cast<std::int64_t>(with_field(kRow1, 19, "-0.00300").find("-0.00300") + 1));
        EXPECT_NE(std::string(e.what()).find("negative standard deviation Se"), std::string::npos) << e.what();
    }
    try {
        parse_pbo_pos(kHeader + kRow1 + with_field(kRow2, 23, "1.5"), "t.pos");
        ADD_FAILURE();
    } catch (const parse_error& e) {
        EXPECT_EQ(e.line(), 39);
        EXPECT_NE(std::string(e.what()).find("correlation Reu out of [-1, 1]"), std::string::npos) << e.what();
    }
}

}  // namespace
