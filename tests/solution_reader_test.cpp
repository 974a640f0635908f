// The format dispatcher (solution_reader.hpp): detection on the real files, the generic table, the
// reference files, and the errors for what it cannot read.

#include <allan/error.hpp>
#include <allan/io/file_text.hpp>
#include <allan/io/gnss_errors.hpp>
#include <allan/io/solution_reader.hpp>
#include <allan/io/text_series.hpp>

#include "support/pbo_sample.hpp"
#include "support/reference.hpp"
#include "support/scratch.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <string>

namespace {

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
