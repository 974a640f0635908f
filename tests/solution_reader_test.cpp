// The format dispatcher (solution_reader.hpp): detection on the real files, the generic table, the
// reference files, and the errors for what it cannot read.

#include <allan/error.hpp>
#include <allan/io/file_text.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>

#include "support/nmea_sentence.hpp"
#include "support/pbo_sample.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"
#include "support/ubx_frame.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

namespace {

using allan::test::nmea_line;

using namespace allan::io;
using allan::test::data_path;
using allan::test::example_data_path;
using allan::test::scratch_path;

std::string write(const std::string& name, const std::string& text) {
    const std::string path = scratch_path(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

TEST(SolutionReader, DetectsEachRealFormat) {
    EXPECT_EQ(read_solution(data_path("gnss/rtklib_demo1_out.pos")).format, "rtklib-enu");
    EXPECT_EQ(read_solution(example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos")).format, "rtklib-llh");
    EXPECT_EQ(read_solution(example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.spp.pos")).epochs.size(), 3600u);
    EXPECT_EQ(read_solution(data_path("gnss/ref_L6.nmea.gz")).format, "nmea");
    using allan::test::pbo_sample::kHeader;
    using allan::test::pbo_sample::kRow1;
    using allan::test::pbo_sample::kRow2;
    const std::string pbo = write("sample.pbo.pos", kHeader + kRow1 + kRow2);
    EXPECT_EQ(read_solution(pbo).format, "pbo");
    EXPECT_EQ(read_solution(pbo).source_format, allan::io::SolutionFormat::pbo);
    EXPECT_TRUE(is_solution_file(pbo));
    EXPECT_FALSE(is_solution_file(data_path("stable32/PHASE.DAT")));
}

TEST(SolutionReader, OneReadThenEitherParser) {
    // read_file_text inflates a .gz; parse_solution_if_recognised takes a solution's text and gives the same
    // epochs as read_solution, and declines a plain series, which parse_text_series then reads.
    const std::string nmea = data_path("gnss/ref_L6.nmea.gz");
    const std::string text = allan::io::read_file_text(nmea);
    EXPECT_NE(text.find("$G"), std::string::npos) << "inflated";
    const std::optional<allan::io::SolutionFile> f = allan::io::parse_solution_if_recognised(text, nmea);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->format, "nmea");
    EXPECT_EQ(f->epochs.size(), read_solution(nmea).epochs.size());
    const std::string series = "# a series\n1.5\n2.5\n";
    EXPECT_FALSE(allan::io::parse_solution_if_recognised(series, "series.txt").has_value());
    EXPECT_EQ(allan::io::parse_text_series(series, "series.txt").values[0].size(), 2);
    EXPECT_THROW(allan::io::read_file_text(data_path("gnss/no_such_file")), allan::parse_error);
}

TEST(SolutionReader, NamedFormatOverridesDetection) {
    const SolutionFile f = read_solution(data_path("gnss/rtklib_demo1_out.pos"), "rtklib-enu");
    EXPECT_EQ(f.kind, PositionKind::enu);
    EXPECT_THROW(read_solution(data_path("gnss/rtklib_demo1_out.pos"), "gpx"), allan::invalid_argument);
    EXPECT_THROW(read_solution(data_path("stable32/PHASE.DAT")), allan::parse_error);
    try {
        read_solution(data_path("gnss/960627.25.pos"));
        ADD_FAILURE() << "a GSI coordinate file read as solutions";
    } catch (const allan::parse_error& e) {
        EXPECT_NE(std::string(e.what()).find("--ref-file"), std::string::npos) << e.what();
    }
}

TEST(SolutionReader, GenericTableOfTimeAndEcef) {
    // At (0°, 0°, 0 m) east = +y, north = +z, up = +x: a table of ECEF rows, one epoch missing.
    const std::string path = write("table.txt",
                                   "# t x y z\n"
                                   "0 6378137.5 0.25 -0.5\n"
                                   "2 6378137.0 0.00 0.0\n"
                                   "3 6378136.5 -0.25 0.5\n");
    const SolutionFile f = read_solution(path, "table:xyz:1,2,3,4");
    EXPECT_EQ(f.source_format, allan::io::SolutionFormat::table);
    ASSERT_EQ(f.epochs.size(), 3u);
    const ErrorSeries s = gnss_errors(f, ReferenceChoice::at(Geodetic{0, 0, 0}));
    EXPECT_EQ(s.grid.tau0, 1.0);
    EXPECT_EQ(s.gaps, 1);
    EXPECT_NEAR(s.e(0), 0.25, 1e-9);
    EXPECT_NEAR(s.n(3), 0.5, 1e-9);
    EXPECT_NEAR(s.u(3), -0.5, 1e-9);
    EXPECT_THROW(read_solution(path, "table:xyz:1,2,3"), allan::invalid_argument);
    EXPECT_THROW(read_solution(path, "table:gps:1,2,3,4"), allan::invalid_argument);
    EXPECT_THROW(read_solution(path, "table:xyz:1,2,3,0"), allan::invalid_argument);
}

// A NAV-TIMEGPS (week 2100) and a NAV-PVT with a 3D fix at iTOW [ms], latitude 36.1°, longitude 140.08°.
std::string ubx_epoch(std::uint32_t itow) {
    using allan::test::ubx_frame;
    using allan::test::UbxPayload;
    return ubx_frame(0x01, 0x20, UbxPayload(16).u4(0, itow).i2(8, 2100).u1(11, 0x07).bytes()) +
           ubx_frame(0x01, 0x07, UbxPayload(92).u4(0, itow).u1(20, 3).u1(21, 0x01).i4(24, 1400800000).i4(28, 361000000).i4(32, 70000).bytes());
}

TEST(SolutionReader, UbxDetectedAndPreferredToTheNmeaBesideIt) {
    const std::string rmc = nmea_line("GPRMC,000001.00,A,3606.0000,N,14004.8000,E,0.0,0.0,010520,,,A");
    const std::string gga = nmea_line("GPGGA,000001.00,3606.0000,N,14004.8000,E,1,08,1.0,30.0,M,40.0,M,,");
    const std::string gga2 = nmea_line("GPGGA,000002.00,3606.0000,N,14004.8000,E,1,08,1.0,30.0,M,40.0,M,,");
    const std::string path = write("mixed.ubx", ubx_epoch(1000) + rmc + gga + ubx_epoch(2000) + gga2);
    const SolutionFile u = read_solution(path);
    EXPECT_EQ(u.format, "ubx-nav-pvt");
    ASSERT_EQ(u.epochs.size(), 2u);
    EXPECT_EQ(u.epochs[1].time, 2100 * 604800.0 + 2.0);
    EXPECT_NEAR(u.epochs[0].a, 36.1, 1e-12);
    ASSERT_EQ(u.notes.size(), 1u);
    EXPECT_NE(u.notes[0].find("2 NMEA GGA/GNS sentence(s)"), std::string::npos) << u.notes[0];
    EXPECT_EQ(read_solution(path, "ubx").epochs.size(), 2u);
    // Named nmea: the sentences, with the UBX frames passed over and counted.
    const SolutionFile n = read_solution(path, "nmea");
    EXPECT_EQ(n.format, "nmea");
    ASSERT_EQ(n.epochs.size(), 2u);
    EXPECT_EQ(n.epochs[0].time, seconds_since_gps_epoch(2020, 5, 1, 0, 0, 1));
    EXPECT_EQ(skipped_summary(n), "4 UBX frames");
    EXPECT_TRUE(is_solution_file(path));
    // UBX frames without positions are UBX to the detector, and the UBX reader says what is missing.
    const std::string other = write("other.ubx", allan::test::ubx_frame(0x0A, 0x04, std::string(40, 'v')));
    EXPECT_TRUE(is_solution_file(other));
    try {
        read_solution(other);
        ADD_FAILURE() << "no error";
    } catch (const allan::parse_error& e) {
        EXPECT_NE(std::string(e.what()).find("no UBX position frame"), std::string::npos) << e.what();
    }
}

TEST(SolutionReader, NmeaAfterBinaryBytesAndTheDateOption) {
    // A GGA after binary bytes on its line is still NMEA; a log without RMC/ZDA takes the date option.
    const std::string path = write("binary.nmea", std::string("\x01\x00\xfe", 3) +
                                                      nmea_line("GNGGA,120000.00,3606.0000,N,14004.8000,E,4,08,1.0,30.0,M,40.0,M,,") +
                                                      nmea_line("GNGGA,120001.00,3606.0000,N,14004.8000,E,4,08,1.0,30.0,M,40.0,M,,"));
    EXPECT_THROW(read_solution(path), allan::parse_error);  // no date
    const SolutionFile f = read_solution(path, "auto", SolutionReadOptions{"2021-03-04"});
    EXPECT_EQ(f.format, "nmea");
    ASSERT_EQ(f.epochs.size(), 2u);
    EXPECT_EQ(f.epochs[0].time, seconds_since_gps_epoch(2021, 3, 4, 12, 0, 0));
    EXPECT_EQ(skipped_summary(f), "1 run of binary data");
    EXPECT_THROW(read_solution(path, "nmea", SolutionReadOptions{"2021-13-04"}), allan::invalid_argument);
}

TEST(SolutionReader, NamedRtklibFormatContradictingTheTitlesIsRefused) {
    const std::string llh = example_data_path("madoca_malib_tsukuba_2024/MALIB_OSS_data_obsnav_240822-1100.pp.pos");
    try {
        read_solution(llh, "rtklib-xyz");
        ADD_FAILURE() << "degrees read as metres";
    } catch (const allan::parse_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("format rtklib-xyz was named, but the column titles say latitude"), std::string::npos) << what;
    }
    EXPECT_EQ(read_solution(llh, "rtklib-llh").format, "rtklib-llh");
}

TEST(SolutionReader, ReferenceFiles) {
    // GSI: the row of the epoch's UTC date. 2019-08-27 16:00 (the CLAS session) → that day's F3 row.
    const double t = seconds_since_gps_epoch(2019, 8, 27, 16, 0, 20);
    const Geodetic g = read_reference_file(data_path("gnss/960627.19.pos"), t);
    EXPECT_NEAR(g.lat, 36.103633693, 1e-9);
    EXPECT_NEAR(g.lon, 140.08631873, 1e-8);
    // A date the file does not hold.
    EXPECT_THROW(read_reference_file(data_path("gnss/960627.19.pos"), seconds_since_gps_epoch(2025, 6, 6, 0, 0, 0)),
                 allan::invalid_argument);
    // PBO: the header's NEU reference, longitude 236.09° E → −123.91°.
    const std::string pbo =
        write("ref.pbo.pos", allan::test::pbo_sample::kHeader + allan::test::pbo_sample::kRow1);
    const Geodetic p = read_reference_file(pbo, t);
    EXPECT_NEAR(p.lat, 40.5, 1e-12);
    EXPECT_NEAR(p.lon, 236.09 - 360.0, 1e-9);
    EXPECT_NEAR(p.h, 100.0, 1e-12);
}

}  // namespace

TEST(SolutionReader, SkippedSummaryReadsOneInTheSingular) {
    allan::io::SolutionFile f;
    f.skip_counts = {{"comment lines", 1}, {"runs of binary data", 2}, {"UBX frames with a bad checksum", 1},
                     {"epochs without a fix", 1}};
    EXPECT_EQ(allan::io::skipped_summary(f),
              "1 comment line, 2 runs of binary data, 1 UBX frame with a bad checksum, 1 epoch without a fix");
}
